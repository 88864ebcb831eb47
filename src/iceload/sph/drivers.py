"""The drivers of the SPH passes: one template for every loop over particles and their
neighbours, from which each pass's compiled function is generated.

A pass is declared (sph/passes.py) as pure functions and the records they read:

- ``setup``: the pass's constants, once per call (kernel constants, a sound speed);
- ``start``: per particle i, values read once for all its pairs (x_i, v_i, ...);
- ``sweeps``: zero or more folds over a neighbour list, each a ``pair`` function of (i, j,
  ...) returning one increment per accumulator (summed, or max-ed), optionally guarded by a
  condition on particle i;
- ``finish``: per particle, from the accumulators to the outputs (it writes particle i's
  entries only).

Each function is compiled with ``inline="always"``, so that Numba inlines it into the
generated pass at its own IR level: the whole pass (loop and physics) is one function and
one LLVM module, as a hand-written pass is. That matters for more than speed: the passes are
compiled with fastmath, under which LLVM may reorder arithmetic across what it can see; a
pass that called separately compiled functions could give other bits when loaded from the
cache than when compiled in the process, and iceload's runs must give the same bits however
the code reached the process (resume, thread count and symmetry are checked bit for bit).

Parameters are wired by name. Every parameter of every function must be one of: ``i``,
``j`` (in a pair function), a name bound from the pass's records (``bind``), an argument of
the pass, a value returned by ``setup`` or ``start`` (their ``return`` statement names what
they return, as a tuple of plain names), or an accumulator of a sweep. The generator checks
that each resolves and that each pair function returns as many values as its sweep has
accumulators, and says which name is missing otherwise.

Why generated source and not a driver taking its functions as arguments (measured, Numba
0.61; docs/design-notes.md): a jitted function taking functions as arguments cannot be
cached, or pays about 30 us typing them on each call from Python; a factory closing over
them is not cached (a second of compilation in every process). The generated module,
``sph/generated/<formulation>.py``, is ordinary source: it is cached by Numba as any module is, it
can be read and stepped through, and a test checks that it is what this template makes of
sph/passes.py (``python -m iceload.sph.passes`` writes it again after a change).

The drivers are the only code that knows the neighbour layout (a CSR list: the pairs of i are
``j[offsets[i] : offsets[i] + n[i]]``) and the threads (``prange`` over i; each thread
writes only particle i's entries, so the results do not depend on the schedule). Another
backend (a GPU kernel per pass) would be another template over the same declarations. The
pair functions read whatever they need of j by index, so a smoothing length per particle
(h_i, h_j from an array) changes pair functions, not the drivers (tests/unit/test_drivers.py
generates such a pass and checks it by hand).
"""
from __future__ import annotations

import ast
import inspect
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

GENERATED = Path(__file__).with_name("generated")     # the package of generated modules


def generated_path(name: str) -> Path:
    """The file of the generated module ``name`` (sph/generated/<name>.py)."""
    return GENERATED / f"{name}.py"


@dataclass(frozen=True)
class Sweep:
    """One fold over a neighbour list: for each pair (i, j), acc_k <- acc_k op pair(...)[k],
    in the order of acc (a name may appear twice: a pair adding two terms to one sum).

    acc: the accumulators, in the order of the pair function's return; op "+" (sum) or "max";
    init: their start value ("0.0"), or None where ``start`` returns them; when: a Python
    condition on the pass's names under which the sweep runs (else the accumulators keep their
    start values); neighbours: the record of the list (its fields offsets, j, n)."""
    pair: object
    acc: tuple[str, ...]
    op: str = "+"
    init: str | None = "0.0"
    when: str | None = None
    neighbours: str = "pairs"


@dataclass(frozen=True)
class Pass:
    """One compiled pass: a loop over ``count`` particles (an expression of the bound names).
    args: the compiled function's arguments (records, scalars); bind: local name -> field
    expression (``"x": "pts.x"``), one per statement before the loop (records.py says why);
    setup: one function, called once; start, finish: functions called in order per particle
    (before and after the sweeps; any of them may return named values for those after it);
    groups: name -> accumulators, a tuple handed to the finishing functions under that name;
    parallel/fastmath: Numba's options."""
    name: str
    doc: str
    args: tuple[str, ...]
    bind: dict = field(default_factory=dict)
    count: str = "x.shape[0]"
    setup: object = None
    start: tuple = ()
    sweeps: tuple = ()
    groups: dict = field(default_factory=dict)
    finish: tuple = ()
    parallel: bool = True
    fastmath: bool = True


class DriverError(ValueError):
    """A pass declaration that cannot be generated (a name that resolves to nothing)."""


def _function(fn):
    """The Python function behind a Numba dispatcher (or the function itself)."""
    return getattr(fn, "py_func", fn)


def _parameters(fn) -> list[str]:
    return list(inspect.signature(_function(fn)).parameters)


def _returns(fn) -> tuple[list[ast.expr] | None, bool]:
    """The expressions of ``fn``'s last statement if it is a ``return`` (a tuple's elements, or
    the one value; None if it returns nothing), and whether it is written as a tuple (a
    one-name return not written as one is assigned whole: ``_target``)."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(_function(fn))))
    last = tree.body[0].body[-1]
    if not isinstance(last, ast.Return) or last.value is None:
        return None, False
    value = last.value
    if isinstance(value, ast.Tuple):
        return list(value.elts), True
    return [value], False


def _target(names: list[str], fn) -> str:
    """The left side that takes ``fn``'s return: unpacked where it returns a tuple."""
    if len(names) == 1 and _returns(fn)[1]:
        return names[0] + ","
    return ", ".join(names)


def _returned_names(fn, what: str) -> list[str]:
    values, _ = _returns(fn)
    if values is None:
        return []
    if not all(isinstance(v, ast.Name) for v in values):
        raise DriverError(f"{_function(fn).__name__}: a {what} function returns a tuple of "
                          "plain names (they name what it gives the pass)")
    return [v.id for v in values]


def _call(fn, known: set[str], where: str) -> str:
    params = _parameters(fn)
    missing = [p for p in params if p not in known]
    if missing:
        raise DriverError(f"{where}: {_function(fn).__name__} takes {', '.join(missing)}, which "
                          "the pass does not have (not an argument, a bound field, a setup or "
                          "start value, or an accumulator)")
    return f"{_function(fn).__name__}({', '.join(params)})"


def _step(fn, known: set[str], use, where: str) -> str:
    """The line calling a per-particle function (it may return named values, which become
    known to the functions after it)."""
    use(fn)
    names = _returned_names(fn, "per-particle")
    call = _call(fn, known, where)
    known |= set(names)
    if not names:
        return f"        {call}"
    return f"        {_target(names, fn)} = {call}"


def _groups(spec: Pass, known: set[str], out: list[str], final: bool, indent: str = "        "):
    """Emit the groups whose members are all known (after setup: groups of constants; before
    the sweeps: of start values; after them and after each finishing function, those whose
    members are now all known; ``final``: a group still incomplete at the end is an error). A tuple is built where it
    is used, never returned by a function and unpacked: Numba's array analysis (0.68) fails
    on a nested tuple unpacked in a parallel loop ("Dimension mismatch")."""
    for name, members in spec.groups.items():
        if name in known:
            continue
        missing = [a for a in members if a not in known]
        if missing and not final:
            continue
        if missing:
            raise DriverError(f"{spec.name}: group {name} names {missing}, which nothing "
                              "in the pass gives")
        out.append(f"{indent}{name} = ({', '.join(members)}{',' if len(members) == 1 else ''})")
        known.add(name)


def _lines(spec: Pass) -> tuple[list[str], set[tuple[str, str]]]:
    """The source lines of one pass and the (module, name) pairs it imports."""
    imports = set()

    def use(fn):
        f = _function(fn)
        imports.add((f.__module__, f.__name__))

    known = set(spec.args) | set(spec.bind)
    out = []
    flags = []
    if spec.parallel:
        flags.append("parallel=True")
    if spec.fastmath:
        flags.append("fastmath=True")
    out.append(f"@njit({', '.join(['cache=True'] + flags)})")
    out.append(f"def {spec.name}({', '.join(spec.args)}):")
    out.append(f'    """{spec.doc}"""')
    for name, expr in spec.bind.items():
        out.append(f"    {name} = {expr}")
    lists = []
    for sweep in spec.sweeps:
        if sweep.neighbours not in lists:
            lists.append(sweep.neighbours)
    for rec in lists:
        for f in ("offsets", "j", "n"):
            out.append(f"    _{rec}_{f} = {rec}.{f}")
    if spec.setup is not None:
        use(spec.setup)
        names = _returned_names(spec.setup, "setup")
        out.append(f"    {_target(names, spec.setup)} = "
                   f"{_call(spec.setup, known, spec.name + ' setup')}")
        known |= set(names)
    _groups(spec, known, out, final=False, indent="    ")
    out.append(f"    _n = {spec.count}")
    loop = "prange" if spec.parallel else "range"
    out.append(f"    for i in {loop}(_n):")
    known.add("i")
    for fn in spec.start:
        out.append(_step(fn, known, use, f"{spec.name} start"))
    _groups(spec, known, out, final=False)
    for k, sweep in enumerate(spec.sweeps):
        if sweep.op not in ("+", "max"):
            raise DriverError(f"{spec.name}: a sweep's op is '+' or 'max', not {sweep.op!r}")
        if sweep.init is not None:
            for a in dict.fromkeys(sweep.acc):
                if a not in known:
                    out.append(f"        {a} = {sweep.init}")
        elif not set(sweep.acc) <= known:
            raise DriverError(f"{spec.name}: sweep {k} starts from accumulators that start does "
                              f"not return: {sorted(set(sweep.acc) - known)}")
        known |= set(sweep.acc)
        use(sweep.pair)
        values, _ = _returns(sweep.pair)
        if values is None or len(values) != len(sweep.acc):
            raise DriverError(f"{spec.name}: {_function(sweep.pair).__name__} returns "
                              f"{0 if values is None else len(values)} values for "
                              f"{len(sweep.acc)} accumulators")
        indent = "        "
        if sweep.when is not None:
            out.append(f"{indent}if {sweep.when}:")
            indent += "    "
        rec = sweep.neighbours
        out.append(f"{indent}for _p in range(_{rec}_offsets[i], _{rec}_offsets[i] + "
                   f"_{rec}_n[i]):")
        inner = indent + "    "
        out.append(f"{inner}j = _{rec}_j[_p]")
        incs = [f"_d{m}" for m in range(len(sweep.acc))]
        call = _call(sweep.pair, known | {"j"}, f"{spec.name} sweep {k}")
        out.append(f"{inner}{_target(incs, sweep.pair)} = {call}")
        for a, d in zip(sweep.acc, incs):
            if sweep.op == "+":
                out.append(f"{inner}{a} += {d}")
            else:
                out.append(f"{inner}{a} = max({a}, {d})")
    _groups(spec, known, out, final=False)
    for fn in spec.finish:
        out.append(_step(fn, known, use, f"{spec.name} finish"))
        _groups(spec, known, out, final=False)
    _groups(spec, known, out, final=True)
    return out, imports


HEADER = '''"""Compiled SPH passes, generated by iceload/sph/drivers.py from the declarations in
iceload/sph/passes.py (MODULES). Do not edit: change the declarations or the physics
functions, then run ``python -m iceload.sph.passes`` (a test checks this file is current)."""
# flake8: noqa
from numba import njit, prange
'''


def generate(specs) -> str:
    """The source of the module of compiled passes for the declarations ``specs``."""
    bodies = []
    imports: set[tuple[str, str]] = set()
    for spec in specs:
        lines, used = _lines(spec)
        bodies.append("\n".join(lines))
        imports |= used
    by_module: dict[str, list[str]] = {}
    owner: dict[str, str] = {}
    for module, name in sorted(imports):
        if owner.setdefault(name, module) != module:
            raise DriverError(f"two functions named {name} ({owner[name]} and {module}): the "
                              "generated module imports both by name; rename one")
        by_module.setdefault(module, []).append(name)
    head = [HEADER]
    for module, names in by_module.items():
        head.append(f"from {module} import {', '.join(names)}")
    return "\n".join(head) + "\n\n\n" + "\n\n\n".join(bodies) + "\n"
