"""motioncue from Python: sweeps (motioncue.sweep) and automatic tuning (motioncue.tune) over
the `motioncue replay` tool. The native module motioncue._core is optional here."""

# The LCM types (motioncue.lcmtypes) are generated into the build tree (build/generated/python/
# motioncue/lcmtypes) and installed beside these modules: a `motioncue` folder later on
# sys.path adds its modules to this package (docs/lcm.md).
__path__ = __import__("pkgutil").extend_path(__path__, __name__)
