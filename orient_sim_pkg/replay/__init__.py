"""Re-simulating recorded trials: :mod:`.resimulate` runs a trial's recorded actions on a
fresh simulator, :mod:`.compare` holds the two step by step and names the first divergence,
:mod:`.plot` draws both yaw traces. The bag side (what a trial recorded) is
:mod:`orient_planner_pkg.recording.recorded_trials`; the tool is ``orient-replay BAG
--resimulate``."""
