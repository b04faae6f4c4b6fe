"""motioncue from Python: sweeps (motioncue.sweep) and automatic tuning (motioncue.tune) over
the `motioncue replay` tool. The native module motioncue._core is optional here."""
