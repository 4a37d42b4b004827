"""LubContact from Python.

``lubcontact.lammps(...)`` returns a ``lammps.lammps`` instance (Debian's
python3-lammps) with every LubContact style registered, in serial or under
MPI (pass ``comm=`` an mpi4py communicator, as for ``lammps.lammps``)::

    import lubcontact
    lmp = lubcontact.lammps(cmdargs=["-log", "none", "-screen", "none"])
    lmp.file("in.shear")

The shared library is found through, in order: the LUBCONTACT_LIB
environment variable, the build folder named by LUBCONTACT_BUILD_DIR, the
repository's own build/ folder, and the system library path;
``launcher_path()``, the build's ``lmp_lubcontact``, through the same build
folders and then PATH.

Only ``lammps()`` needs LAMMPS's Python module (it imports it): the analysis
(``lubcontact.analysis``, ``lubcontact.compare``, ``lubcontact.drag_check``)
and the driver ``lubcontact.reversal``, which runs ``lmp_lubcontact``, work
without it.
"""

import ctypes
import ctypes.util
import os
import shutil

__all__ = ["lammps", "launcher_path", "library_path", "styles"]

_REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_library = None


def _from_build_dirs(key):
    """[path of key (library, launcher)] from lubcontact-paths.txt of the build
    folder named by LUBCONTACT_BUILD_DIR and of the repository's build/."""
    found = []
    for build_dir in filter(None, (os.environ.get("LUBCONTACT_BUILD_DIR"),
                                   os.path.join(_REPO, "build"))):
        paths = os.path.join(build_dir, "lubcontact-paths.txt")
        if os.path.exists(paths):
            with open(paths) as f:
                entries = dict(line.strip().split("=", 1) for line in f if "=" in line)
            found.append(entries.get(key))
    return found


def library_path():
    """Path of liblubcontact.so, or raise FileNotFoundError saying how to build it."""
    candidates = [os.environ.get("LUBCONTACT_LIB")] + _from_build_dirs("library")
    candidates.append(ctypes.util.find_library("lubcontact"))
    for path in candidates:
        if path and (os.path.exists(path) or not os.path.isabs(path)):
            return path
    raise FileNotFoundError(
        "liblubcontact.so not found: build it with './lubcontact setup' in the repository, "
        "or set LUBCONTACT_LIB to its path")


def launcher_path():
    """Path of the build's lmp_lubcontact, or raise FileNotFoundError saying how to get it."""
    for path in _from_build_dirs("launcher") + [shutil.which("lmp_lubcontact")]:
        if path and os.path.exists(path):
            return path
    raise FileNotFoundError(
        "lmp_lubcontact not found: build it with './lubcontact setup' in the repository and "
        "set LUBCONTACT_BUILD_DIR to the build folder, or put lmp_lubcontact on PATH")


def _load():
    global _library
    if _library is None:
        # RTLD_GLOBAL: the styles' symbols resolve against the liblammps already loaded
        _library = ctypes.CDLL(library_path(), mode=ctypes.RTLD_GLOBAL)
        _library.lubcontact_register.argtypes = [ctypes.c_void_p]
        _library.lubcontact_register.restype = None
        _library.lubcontact_styles.argtypes = []
        _library.lubcontact_styles.restype = ctypes.c_char_p
    return _library


def styles():
    """The package's styles, e.g. ['pair lubcontact', 'compute lubcontact/stress']."""
    return _load().lubcontact_styles().decode().split(", ")


def lammps(name="", cmdargs=None, ptr=None, comm=None):
    """A ``lammps.lammps`` instance with the LubContact styles registered.

    Arguments are those of ``lammps.lammps``."""
    import lammps as lammps_module    # here: nothing else of the package needs it
    # a copy: lammps.lammps inserts the program name into the list it is given
    cmdargs = list(cmdargs) if cmdargs is not None else None
    lmp = lammps_module.lammps(name=name, cmdargs=cmdargs, ptr=ptr, comm=comm)
    _load().lubcontact_register(lmp.lmp)
    return lmp
