"""The norm monitor: a pure fold of the spec, the contracts and the events (`fold.Monitor`).

The set-up step compiles its hot modules with mypyc, beside their sources (setup.py). Python loads a compiled
module before its source, even one compiled before the source last changed: such a module stops the import and
says how to compile it again.
"""

from pathlib import Path

_here = Path(__file__).parent
for _compiled in _here.glob("*.so"):
    _source = _here / f"{_compiled.name.split('.')[0]}.py"
    if _source.exists() and _source.stat().st_mtime > _compiled.stat().st_mtime:
        raise ImportError(
            f"{_source} changed after it was compiled: run `make setup` to compile it again "
            f"(or delete {_compiled} to run it as plain Python)"
        )
