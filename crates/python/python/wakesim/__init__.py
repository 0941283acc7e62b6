"""wakesim in-process: the same run engine as the command line, stepped from Python.

`Sim` loads a scenario (embedded name or file), trims it, and steps `sim::Sim` tick by tick under
the controls set with `set_controls`; `sweep` and `read_results` run and read campaign sweeps.
No physics lives here: every number comes from the Rust crates the `wakesim` binary uses.
"""

from ._wakesim import Sim as _Sim, read_results, scenarios, sweep

__all__ = ["Sim", "sweep", "read_results", "scenarios"]


class Sim(_Sim):
    """One simulation: `Sim(scenario="approach", seed=None, duration_s=None, rate_hz=None,
    out_rate_hz=None)`; the overrides are those of `wakesim run`."""

    def to_pandas(self):
        """The recorded time series as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.time_series())
