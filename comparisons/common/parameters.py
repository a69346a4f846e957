"""Scene parameters that carry their meaning, units and valid range (dataclass field metadata).

A field of a scene's ``Params`` is declared with ``parameter``; the default stays in the
dataclass and only there, and everything else about the parameter is said once, beside it:

    resolution: int = parameter(64, "left-state particles per unit length along x",
                                units="1/code length", minimum=1)

``problems`` (the generic validator that ``spf run`` calls before any work) and ``describe``
(what ``spf scenes SCENE`` prints) read the same metadata, so the documentation of a parameter
and its check cannot drift apart. Constraints between parameters (Sod's resolution must be a
multiple of 4 x glass_n_per_side) are the scene's optional ``parameter_problems(p)`` hook.
"""

import dataclasses
import math
import numbers
import typing

METADATA_KEY = "spf"


@dataclasses.dataclass(frozen=True)
class Spec:
    """What a parameter means and which values are valid.

    minimum, maximum: inclusive bounds; above, below: exclusive bounds; choices: the valid
    values of a text parameter. Bounds of a tuple parameter apply to each of its entries.
    constraint: a rule the scene's ``parameter_problems`` checks (one that involves other
    parameters), in words for ``spf scenes``: text, or a function of the defaults (name ->
    value) returning text, so that the numbers it quotes are the defaults'.
    """

    meaning: str
    units: str = ""
    minimum: float = None
    maximum: float = None
    above: float = None
    below: float = None
    choices: tuple = None
    constraint: object = None

    def constraint_text(self, defaults):
        if self.constraint is None:
            return ""
        return self.constraint(defaults) if callable(self.constraint) else self.constraint

    def valid_text(self):
        """The valid values in words, e.g. '> 0', 'in [0, 1)', 'one of: kernel, arithmetic'."""
        if self.choices is not None:
            return "one of: " + ", ".join(map(str, self.choices))
        low = (f"[{self.minimum:g}" if self.minimum is not None else
               f"({self.above:g}" if self.above is not None else None)
        high = (f"{self.maximum:g}]" if self.maximum is not None else
                f"{self.below:g})" if self.below is not None else None)
        if low and high:
            if self.minimum is not None and self.minimum == self.maximum:
                return f"= {self.minimum:g}"
            return f"in {low}, {high}"
        if low:
            return (f">= {self.minimum:g}" if self.minimum is not None else f"> {self.above:g}")
        if high:
            return (f"<= {self.maximum:g}" if self.maximum is not None else f"< {self.below:g}")
        return "any"

    def admits(self, value):
        """True if a (type-checked, finite) number lies in the range."""
        return not ((self.minimum is not None and value < self.minimum)
                    or (self.maximum is not None and value > self.maximum)
                    or (self.above is not None and value <= self.above)
                    or (self.below is not None and value >= self.below))



def parameter(default, meaning, *, units="", minimum=None, maximum=None, above=None, below=None,
              choices=None, constraint=None):
    """A dataclass field with its default and its ``Spec`` (meaning, units, valid range, and
    the constraint its scene checks)."""
    spec = Spec(meaning, units, minimum, maximum, above, below,
                None if choices is None else tuple(choices), constraint)
    return dataclasses.field(default=default, metadata={METADATA_KEY: spec})


def spec_of(field):
    """The Spec of a dataclass field, or None for a field declared without ``parameter``."""
    return field.metadata.get(METADATA_KEY)


def default_of(field):
    if field.default is not dataclasses.MISSING:
        return field.default
    return field.default_factory()


def type_name(kind):
    return getattr(kind, "__name__", str(kind))


def describe(params_class):
    """[{name, type, default, meaning, units, valid}] for every field of a Params class."""
    hints = typing.get_type_hints(params_class)
    defaults = {f.name: default_of(f) for f in dataclasses.fields(params_class)}
    rows = []
    for f in dataclasses.fields(params_class):
        spec = spec_of(f) or Spec("(not documented)")
        rule = spec.constraint_text(defaults)
        rows.append({"name": f.name, "type": type_name(hints.get(f.name, object)),
                     "default": default_of(f), "meaning": spec.meaning, "units": spec.units,
                     "valid": spec.valid_text() + (f", {rule}" if rule else "")})
    return rows


def _is_number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _kind_problem(kind, value):
    """Why ``value`` is not of the declared type ``kind`` (None if it is)."""
    origin = typing.get_origin(kind) or kind
    if kind is bool:
        return None if isinstance(value, bool) else "must be true or false"
    if kind is int:
        return (None if isinstance(value, numbers.Integral) and not isinstance(value, bool)
                else "must be a whole number")
    if kind is float:
        if not _is_number(value):
            return "must be a number"
        return None if math.isfinite(value) else "must be a finite number"
    if kind is str:
        return None if isinstance(value, str) else "must be text"
    if origin is tuple:
        if not isinstance(value, tuple):
            return "must be a comma-separated list of numbers"
        bad = [v for v in value if not (_is_number(v) and math.isfinite(v))]
        return f"has entries that are not finite numbers: {bad!r}" if bad else None
    return None


def problems(params_class, values, scene_name):
    """One line per field of ``values`` (name -> value) that breaks its type or its Spec."""
    hints = typing.get_type_hints(params_class)
    lines = []
    for f in dataclasses.fields(params_class):
        if f.name not in values:
            continue
        value = values[f.name]
        spec = spec_of(f)
        where = f"{scene_name}: parameter {f.name} = {value!r}"
        what = f" ({spec.meaning}{', ' + spec.units if spec.units else ''})" if spec else ""
        problem = _kind_problem(hints.get(f.name, object), value)
        if problem is not None:
            lines.append(f"{where} {problem}{what}")
            continue
        if spec is None:
            continue
        if spec.choices is not None:
            if value not in spec.choices:
                lines.append(f"{scene_name}: unknown {f.name} {value!r}; valid: "
                             f"{', '.join(map(str, spec.choices))}{what}")
            continue
        entries = value if isinstance(value, tuple) else (value,)
        if all(_is_number(v) for v in entries) and not all(spec.admits(v) for v in entries):
            each = " (each entry)" if isinstance(value, tuple) else ""
            lines.append(f"{where} is out of range; valid{each}: {spec.valid_text()}{what}")
    return lines
