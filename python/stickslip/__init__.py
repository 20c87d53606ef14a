"""stickslip: design the piezoelectric unimorph legs of stick-slip microrobots.

The engine of the ``stickslip`` command line (Kamali Eigoli & Vossoughi 2010's closed-form
model and a time-domain simulation) for Python::

    import stickslip as ss
    prob = ss.Problem.load("problems/pzt5a_brass_quad.toml")
    opt = prob.optimize(model="simulation", starts=32, seed=0)
    front = prob.pareto(points=25)          # front.tau, front.speed, front.verdict, ...
    sim = prob.simulate(design=opt.design)  # sim.time, sim.body, sim.tip, ...

Every result carries the same fields and values as the command's ``--json`` document, all
in SI units (``stickslip schema COMMAND`` prints the document's JSON Schema, every key with
its meaning): its keys are attributes (a key that is a Python keyword, ``lambda``, is the
attribute ``lambda_``) and ``to_dict()`` gives the document. Long runs release the GIL and
stop on Ctrl-C (``KeyboardInterrupt``). Bad input raises :class:`ProblemError`.

Simulation keywords, accepted wherever a design is simulated, each overriding the problem's
``[simulation]``: ``modes`` (1 to 10), ``damping_ratio`` (a ratio in [0, 1), or
``(low, high)``: both ends and the geometric middle are simulated and the worst counts),
``static_friction``, ``kinetic_friction``, ``cycles`` (a fixed number of periods),
``max_cycles``, ``settle`` (relative spread of the last steps that counts as settled),
``require_settled``, ``vertical`` (simulate the tip's vertical motion: the normal force of
the bending leg, lift-off, flight and touchdown), ``damping_model`` (``"modal"`` or
``"rayleigh"``) with ``rayleigh_ratios`` ``(xi1, xi2)`` and ``rayleigh_frequencies``
``(f1, f2)`` (Hz, or texts with units); a ``damping_ratio`` is the modal model's and
replaces the file's damping of either model. ``threads`` is the number of worker threads
(default: all cores).

Robust keywords of ``evaluate`` and ``optimize``, the command line's flags: ``tolerances``
(a dict of a ``[tolerances]`` table's keys, which replaces the file's table), ``samples``
(``--samples``), and of ``optimize`` ``objective`` (``"nominal"``, ``"p10"`` or
``"yield"``, ``--objective``).

Every document starts, as the command line's, with ``problem`` (``name``, and ``file`` as
given to :meth:`Problem.load`, ``None`` from :meth:`Problem.from_toml`) and ``version``.
"""

from __future__ import annotations

import copy as _copy
import keyword as _keyword
from collections.abc import Mapping
from os import PathLike
from typing import Any, Dict, Iterator, Optional, Sequence, Tuple, Union

import numpy as _np

from . import _native
from .errors import InfeasibleError, ProblemError, ProblemFileError

__version__ = _native.__version__

__all__ = [
    "Problem",
    "Result",
    "Front",
    "Simulation",
    "materials",
    "check",
    "ProblemError",
    "ProblemFileError",
    "InfeasibleError",
]

Quantity = Union[float, str]
Damping = Union[float, Tuple[float, float]]


def _attribute(key: str) -> str:
    return key + "_" if _keyword.iskeyword(key) else key


def _key(attribute: str) -> str:
    if attribute.endswith("_") and _keyword.iskeyword(attribute[:-1]):
        return attribute[:-1]
    return attribute


class Result(Mapping):
    """A command's result: its ``--json`` document, each key also an attribute."""

    def __init__(self, document: Dict[str, Any]) -> None:
        self._document = document

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        try:
            return self._document[_key(name)]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r} (fields: {', '.join(self._document)})"
            ) from None

    def __getitem__(self, key: str) -> Any:
        return self._document[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._document)

    def __len__(self) -> int:
        return len(self._document)

    def __dir__(self) -> list:
        return sorted(set(super().__dir__()) | {_attribute(k) for k in self._document})

    def __repr__(self) -> str:
        fields = ", ".join(f"{_attribute(k)}=..." for k in self._document)
        return f"{type(self).__name__}({fields})"

    def to_dict(self) -> Dict[str, Any]:
        """The document as a new dict (as ``json.loads`` of the command's ``--json``)."""
        return _copy.deepcopy(self._document)


class Front(Result):
    """A Pareto front of speed against roughness tolerance ``mu_max``: ``points`` (each the
    answer at one target ``tau``), ``anchors``, ``dropped``, and its columns as arrays
    (``tau``, ``speed``, ``mu_max``, ``simulated_speed``, ``verdict``)."""

    def column(self, key: str) -> _np.ndarray:
        """One key of every point as an array (``None`` becomes NaN)."""
        values = [p.get(key) for p in self._document["points"]]
        return _np.array([_np.nan if v is None else v for v in values], dtype=float)

    @property
    def tau(self) -> _np.ndarray:
        """The epsilon-constraint targets of ``mu_max``."""
        return self.column("tau")

    @property
    def speed(self) -> _np.ndarray:
        """The model's speed at each point, m/s."""
        return self.column("speed")

    @property
    def mu_max(self) -> _np.ndarray:
        """The roughness tolerance ``mu_max`` (eq. 44) of each point."""
        return self.column("mu_max")

    @property
    def simulated_speed(self) -> _np.ndarray:
        """The simulated speed of each point's design, m/s (NaN where it was not simulated,
        ``validate=False`` on a formula front)."""
        return self.column("simulated_speed")

    @property
    def verdict(self) -> _np.ndarray:
        """The simulation's verdict on each point (``"walks"``, ``"backwards"``, ...; ``""``
        where it was not simulated), as an array of strings."""
        verdicts = [(p.get("validation") or {}).get("verdict") or "" for p in self._document["points"]]
        return _np.array(verdicts, dtype=str)


class Simulation(Result):
    """A time-domain simulation: the ``simulate --json`` report (``simulated``,
    ``analytic``, ``settled``, ...) and the trajectory as arrays in SI: ``time`` (s),
    ``voltage`` (V), ``tip`` and ``body`` positions (m), ``centre_of_mass`` (m),
    ``friction`` (N), ``normal_force`` (N), ``tip_height`` (m), ``slipping`` and ``flying``
    (bool). Each exact step is a sample (the worst damping
    case's, with a range)."""

    def __init__(self, document: Dict[str, Any], arrays: Optional[Dict[str, _np.ndarray]]) -> None:
        super().__init__(document)
        self._arrays = arrays or {}

    def _array(self, name: str) -> _np.ndarray:
        if name not in self._arrays:
            raise AttributeError(f"no trajectory: simulate(..., trajectory=True) records {name}")
        return self._arrays[name]

    time = property(lambda self: self._array("time"), doc="Time, s.")
    voltage = property(lambda self: self._array("voltage"), doc="Drive voltage (eq. 1), V.")
    tip = property(lambda self: self._array("tip"), doc="Tip position, m.")
    body = property(lambda self: self._array("body"), doc="Body position, m.")
    centre_of_mass = property(lambda self: self._array("centre_of_mass"), doc="Centre of mass, m.")
    friction = property(lambda self: self._array("friction"), doc="Friction force on the tip, N.")
    slipping = property(lambda self: self._array("slipping"), doc="Whether the tip slips.")
    flying = property(lambda self: self._array("flying"),
                      doc="Whether the tip is off the floor (always False without ``vertical``).")
    normal_force = property(lambda self: self._array("normal_force"),
                            doc="Normal force of the floor on the tip, N.")
    tip_height = property(lambda self: self._array("tip_height"),
                          doc="Tip height above the floor, m (0 without ``vertical``).")


def _options(given: Dict[str, Any]) -> Dict[str, Any]:
    return {k: v for k, v in given.items() if k != "self"}


class Problem:
    """A checked problem: the TOML file's materials, robot, floor, bounds, constraints,
    design and simulation settings (see docs/src/problem-files.md for the format)."""

    def __init__(self, native: "_native.Problem") -> None:
        self._native = native

    @classmethod
    def load(cls, path: Union[str, "PathLike[str]"]) -> "Problem":
        """Reads and checks a problem file. Raises :class:`ProblemError` naming the key,
        line and column of bad input, :class:`ProblemFileError` for a file that cannot be
        read (missing, a folder, not UTF-8 text)."""
        return cls(_native.Problem.load(path))

    @classmethod
    def from_toml(cls, text: str, name: str = "problem") -> "Problem":
        """Checks a problem given as TOML text; ``name`` names it when it has no ``name``."""
        return cls(_native.Problem.from_toml(text, name))

    @property
    def name(self) -> str:
        """The problem's name (its ``name`` key, or the file's stem)."""
        return self._native.name

    def __repr__(self) -> str:
        return f"Problem({self.name!r})"

    def evaluate(self, *, design: Optional[Dict[str, Quantity]] = None, validate: bool = True,
                 tolerances: Optional[Dict[str, Any]] = None, samples: Optional[int] = None,
                 modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
                 static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
                 cycles: Optional[int] = None, max_cycles: Optional[int] = None,
                 settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, threads: Optional[int] = None) -> Result:
        """Performance and constraints of a design (``evaluate --json``): ``design``,
        ``performance``, ``constraints``, ``feasible``, and with ``validate`` the
        simulation's ``validation`` (verdict). ``design`` is a dict of design variables in
        SI or as texts with units (``{"leg_length": "10 mm"}``); omitted ones come from
        the problem's ``[design]`` or what it fixes. Default: the problem's ``[design]``.
        With ``validate`` and tolerances (the file's ``[tolerances]``, or ``tolerances``, a
        dict of that table's keys that replaces it: ``{"leg_length": "2%", "friction":
        [0.25, 0.35]}``), also ``robustness`` over their sample; ``samples`` overrides its
        count (``--samples``) and needs tolerances."""
        return Result(self._native.evaluate(**_options(locals())))

    def optimize(self, *, model: Optional[str] = None, objective: Optional[str] = None,
                 tolerances: Optional[Dict[str, Any]] = None, samples: Optional[int] = None,
                 starts: int = 32, seed: int = 0,
                 validate: bool = True, threads: Optional[int] = None,
                 modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
                 static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
                 cycles: Optional[int] = None, max_cycles: Optional[int] = None,
                 settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, require_settled: bool = False) -> Result:
        """The fastest design under every constraint (``optimize --json``): ``model``
        ``"simulation"`` (default, or the file's ``[optimize] model``) maximises the
        simulated speed, ``"formula"`` the closed-form one with its KKT certificate.
        Fields: ``status`` (``optimal``, ``infeasible``, ``not_converged``), ``design``,
        ``performance``, ``constraints``, ``bounds``, ``solver``; the simulation model adds
        ``simulated``; both ``validation`` (the formula's unless ``validate=False``).
        With tolerances (the file's ``[tolerances]``, or ``tolerances`` as for
        :meth:`evaluate`, ``samples`` overriding their count) the simulated optimum adds
        ``robustness``, without them ``sensitivity``. ``objective`` (``--objective``;
        default: the file's ``[optimize] objective``, else ``"nominal"``) ``"p10"`` or
        ``"yield"`` maximises the tenth-percentile speed or the yield over the tolerances
        instead, in the simulation model only, and adds ``objective`` (the nominal
        optimum's figures beside)."""
        return Result(self._native.optimize(**_options(locals())))

    def pareto(self, *, points: int = 25, tolerance_range: Optional[Tuple[float, float]] = None,
               model: Optional[str] = None, starts: int = 32, seed: int = 0,
               validate: bool = True, threads: Optional[int] = None,
               modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
               static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
               cycles: Optional[int] = None, max_cycles: Optional[int] = None,
               settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, require_settled: bool = False) -> Front:
        """The front of speed against roughness tolerance ``mu_max`` (``pareto --json``),
        of the formula (default) or the simulated speed (``model="simulation"``, minutes).
        Raises :class:`InfeasibleError` when no design is feasible."""
        return Front(self._native.pareto(**_options(locals())))

    def rank(self, *, piezos: Sequence[str] = (), metals: Sequence[str] = (),
             model: Optional[str] = None, starts: int = 32, seed: int = 0,
             validate: bool = True, threads: Optional[int] = None,
             modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
             static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
             cycles: Optional[int] = None, max_cycles: Optional[int] = None,
             settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, require_settled: bool = False) -> Result:
        """The problem optimised for every piezo-and-metal pair of the library (or of
        ``piezos`` x ``metals``) and for the problem's own pair, fastest first (``rank --json``):
        ``model``, ``ranking`` (each row's ``own`` marks the problem's own pair)."""
        return Result(self._native.rank(**_options(locals())))

    def sweep(self, param: str, from_: Quantity, to: Quantity, *, steps: int = 21,
              optimize: bool = False, model: Optional[str] = None, starts: int = 32,
              seed: int = 0, validate: bool = True, threads: Optional[int] = None,
              modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
              static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
              cycles: Optional[int] = None, max_cycles: Optional[int] = None,
              settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, require_settled: bool = False) -> Result:
        """One parameter moved from ``from_`` to ``to`` (SI, or texts with units such as
        ``"1 g"``) in ``steps`` values (``sweep --json``): the fixed design, or with
        ``optimize=True`` the optimum at each value. Parameters: friction, body_mass, legs,
        damping_ratio, modes, any design variable; optimising also max_voltage,
        max_frequency, max_leg_length."""
        opts = _options(locals())
        opts["from"] = opts.pop("from_")
        return Result(self._native.sweep(**opts))

    def simulate(self, *, design: Optional[Dict[str, Quantity]] = None, trajectory: bool = True,
                 modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
                 static_friction: Optional[float] = None, kinetic_friction: Optional[float] = None,
                 cycles: Optional[int] = None, max_cycles: Optional[int] = None,
                 settle: Optional[float] = None, vertical: bool = False,
                 damping_model: Optional[str] = None,
                 rayleigh_ratios: Optional[Tuple[float, float]] = None,
                 rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None, threads: Optional[int] = None) -> Simulation:
        """The time-domain simulation of a design from rest (``simulate --json``), with the
        trajectory as arrays unless ``trajectory=False``. ``design`` as for
        :meth:`evaluate`; default: the problem's ``[design]``."""
        document, arrays = self._native.simulate(**_options(locals()))
        return Simulation(document, arrays)

    def frequency_scan(self, low: Quantity, high: Quantity, count: int = 21, *,
                       design: Optional[Dict[str, Quantity]] = None,
                       modes: Optional[int] = None, damping_ratio: Optional[Damping] = None,
                       static_friction: Optional[float] = None,
                       kinetic_friction: Optional[float] = None, cycles: Optional[int] = None,
                       max_cycles: Optional[int] = None, settle: Optional[float] = None,
                       vertical: bool = False, damping_model: Optional[str] = None,
                       rayleigh_ratios: Optional[Tuple[float, float]] = None,
                       rayleigh_frequencies: Optional[Tuple[Quantity, Quantity]] = None,
                       threads: Optional[int] = None) -> Result:
        """Simulated speed against drive frequency beside the formula's, ``count``
        frequencies from ``low`` to ``high`` (``simulate --frequency-scan --json``):
        ``points``, ``peak_frequency``, ``agreement_ceiling``."""
        return Result(self._native.frequency_scan(**_options(locals())))


def materials() -> Result:
    """The built-in piezo ceramics and leg metals, each with its source (``materials
    --json``): ``piezos`` and ``metals``, lists of dicts in SI."""
    return Result(_native.materials())


def check(path: Union[str, "PathLike[str]"] = "problems", *, bless: Union[bool, str] = False,
          rtol: float = 1e-6, model: Optional[str] = None, starts: int = 32, seed: int = 0,
          threads: Optional[int] = None) -> Result:
    """Re-optimises every problem of a folder (or one problem file) and compares it with
    its expected result in ``FOLDER/expected/NAME.json`` (``check --json``): ``passed``,
    ``rtol``, ``folder`` and ``problems`` (each ``problem``, ``result``: ``ok``, ``moved``
    with its ``changes``, ``missing_expected``; blessing: ``blessed``, ``unchanged``,
    ``not_blessed``). ``model`` checks one model's optimum (default: both); ``rtol`` is the
    relative tolerance for speed, ``mu_max`` and each design variable. ``bless=True``
    rewrites the expected files that changed (only of problems that solved), ``bless=NAME``
    only that problem's."""
    return Result(_native.check(path=path, bless=bless, rtol=rtol, model=model, starts=starts,
                                seed=seed, threads=threads))


# the names above that only annotate or build the API, kept out of dir(stickslip)
del Any, Dict, Iterator, Mapping, Optional, PathLike, Sequence, Tuple, Union
del Quantity, Damping, annotations
