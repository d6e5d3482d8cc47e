"""Where work runs and what it draws: parallel jobs (joblib, Dask), PNG figures, and the adapter
from a Gymnasium environment to a skill."""
