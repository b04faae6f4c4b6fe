"""Build tree only (copied by src/CMakeLists.txt to build/generated/python/motioncue/):
makes ``motioncue.lcmtypes`` (the lcm-gen bindings generated beside this file) importable
from the build tree. Installed, ``lcmtypes/`` goes into the folder of the ``motioncue``
Python package itself (docs/lcm.md); this file is not installed. ``extend_path`` lets a
``motioncue`` folder later on sys.path (the package's sources) add its modules.
"""
__path__ = __import__("pkgutil").extend_path(__path__, __name__)
