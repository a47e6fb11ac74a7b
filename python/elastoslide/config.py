"""Run configurations in TOML: parsed, validated (errors name the key), turned into
the model objects.

Layout (see ``examples/*.toml``)::

    title = "..."                 # optional
    [body]      shape = "box" | "round" | "file"; box: length, width, height, divisions = [nz, nx, ny];
                round: length, radius, divisions = [nz, n_around, n_radial]; either with a profile
                ([body.profile]: z and width, height or radius, piecewise linear in Z); file: file
    [material]  model = "st_venant_kirchhoff" | "neo_hookean", young, poisson, density
    [floor]     mu, epsilon, normal_pressure, law, forward, backward, lateral, form, contact,
                contact_stiffness, patches ([[floor.patches]]: x, z, mu or forward, backward,
                lateral)  # omit the table for a floating body; mu is a number (a friction
                          # field mu(x, z) is a Python callable, which TOML cannot hold:
                          # patches are the configuration's way)
    [run]       t_end, tolerance, dt, adaptive, output_interval, integrator, rho_infinity, alpha,
                gravity, element
    [output]    snapshot_times, magnify, vtk, gif
    [[loads]]   type = "end_torque" | "section_torque" | "nodal_force" | "active_moment",
                label, and the load's own keys
    [[obstacles]] type = "incline" | "half_space" | "peg" | "box" | "terrain", the shape's
                keys, and mu, epsilon, law, contact_stiffness, face_set

A program is a number (constant) or a table with ``type`` = "constant", "piecewise_linear",
"trapezoid", "pulse_train", "sine", "sum" or "scaled"; an active moment's ``moment`` may
also be a table of ``type = "travelling_wave"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Real
from pathlib import Path

import numpy as np

from .model import programs as pg
from ._core import NeoHookean, StVenantKirchhoff
from .model.floor import RoughPlane
from .model.loads import ActiveMoment, EndTorque, NodalForce, SectionTorque
from .model.mesh import Beam, HexMesh, RoundBeam
from .model.mesh_file import read_mesh
from .model.obstacles import Box, HalfSpace, Incline, Peg, Terrain
from .model.simulation import DEFAULTS, Simulation

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    import tomli as tomllib


class ConfigError(ValueError):
    """A configuration that cannot be run; the message names the key."""


class UnknownKey(ConfigError):
    """A key the configuration layout does not have (a study tells its unknown parameter paths by it)."""


NUMBER, TEXT, FLAG, TABLE, ANY = "a number", "a string", "true or false", "a table", "a value"

# Per table: key -> (kind, default); REQUIRED marks keys without a default.
REQUIRED = object()
SCHEMA = {
    "": {"title": (TEXT, ""), "body": (TABLE, REQUIRED), "material": (TABLE, REQUIRED), "floor": (TABLE, None),
         "run": (TABLE, REQUIRED), "output": (TABLE, {}), "loads": ("a list of tables", []),
         "obstacles": ("a list of tables", [])},
    # Required by shape (BODY_SHAPES), checked once the shape is known.
    "body": {"shape": (TEXT, "box"), "length": (NUMBER, None), "width": (NUMBER, None), "height": (NUMBER, None),
             "radius": (NUMBER, None), "divisions": ("a list of three integers", None), "profile": (TABLE, None),
             "file": (TEXT, None)},
    "material": {"model": (TEXT, "st_venant_kirchhoff"), "young": (NUMBER, REQUIRED),
                 "poisson": (NUMBER, REQUIRED), "density": (NUMBER, REQUIRED)},
    "floor": {"mu": (NUMBER, 1.0), "epsilon": (NUMBER, 1e-4), "normal_pressure": (TEXT, "weight"),
              "law": (TEXT, "paper"), "forward": (NUMBER, None), "backward": (NUMBER, None),
              "lateral": (NUMBER, None), "form": (TEXT, "direction"), "contact": (TEXT, "bilateral"),
              "contact_stiffness": (NUMBER, 0.0), "patches": ("a list of tables", [])},
    "run": {"t_end": (NUMBER, REQUIRED), "tolerance": (NUMBER, DEFAULTS.tolerance), "dt": (NUMBER, None),
            "adaptive": (FLAG, DEFAULTS.adaptive), "output_interval": (NUMBER, None),
            "integrator": (TEXT, DEFAULTS.integrator), "rho_infinity": (NUMBER, DEFAULTS.rho_infinity),
            "alpha": (NUMBER, DEFAULTS.alpha), "gravity": (NUMBER, 9.81), "element": (TEXT, "stabilized")},
    "output": {"snapshot_times": ("a list of numbers", None), "magnify": (NUMBER, 1.0), "vtk": (FLAG, True),
               "gif": (FLAG, True)},
}
LOADS = {
    "end_torque": {"end": (TEXT, REQUIRED), "moment": (ANY, REQUIRED), "follower": (FLAG, True)},
    "section_torque": {"z": (NUMBER, REQUIRED), "moment": (ANY, REQUIRED), "follower": (FLAG, True)},
    "nodal_force": {"nodes": (TEXT, REQUIRED), "force": ("a list of three numbers", REQUIRED),
                    "factor": (ANY, 1.0)},
    "active_moment": {"moment": (ANY, REQUIRED), "axis": (TEXT, "Y")},
}
PROGRAMS = {
    "constant": {"value": (NUMBER, REQUIRED)},
    "piecewise_linear": {"times": ("a list of numbers", REQUIRED), "values": ("a list of numbers", REQUIRED)},
    "trapezoid": {"rise": (NUMBER, REQUIRED), "hold": (NUMBER, REQUIRED), "fall": (NUMBER, REQUIRED),
                  "start": (NUMBER, 0.0), "amplitude": (NUMBER, 1.0)},
    "pulse_train": {"pulse": (ANY, REQUIRED), "period": (NUMBER, REQUIRED), "count": (NUMBER, 0)},
    "sine": {"amplitude": (NUMBER, REQUIRED), "period": (NUMBER, REQUIRED), "phase": (NUMBER, 0.0)},
    "sum": {"terms": ("a list of programs", REQUIRED)},
    "scaled": {"program": (ANY, REQUIRED), "factor": (NUMBER, 1.0), "shift": (NUMBER, 0.0)},
}
WAVE = {"amplitude": (NUMBER, REQUIRED), "period": (NUMBER, REQUIRED), "wavelength": (NUMBER, REQUIRED),
        "phase": (NUMBER, 0.0), "envelope": (ANY, 1.0)}
# [[obstacles]]: type -> the shape's keys; every obstacle also takes OBSTACLE_FRICTION's.
OBSTACLES = {
    "incline": (Incline, {"angle": (NUMBER, REQUIRED), "point": ("a list of three numbers", [0.0, 0.0, 0.0])}),
    "half_space": (HalfSpace, {"point": ("a list of three numbers", [0.0, 0.0, 0.0]),
                               "normal": ("a list of three numbers", REQUIRED)}),
    "peg": (Peg, {"x": (NUMBER, REQUIRED), "z": (NUMBER, REQUIRED), "radius": (NUMBER, REQUIRED)}),
    "box": (Box, {"lower": ("a list of three numbers", REQUIRED), "upper": ("a list of three numbers", REQUIRED)}),
    "terrain": (Terrain, {"x": ("a list of numbers", REQUIRED), "z": ("a list of numbers", REQUIRED),
                          "heights": ("a list of lists of numbers (one per z)", REQUIRED)}),
}
OBSTACLE_FRICTION = {"mu": (NUMBER, 0.0), "epsilon": (NUMBER, 1e-4), "law": (TEXT, "paper"),
                     "contact_stiffness": (NUMBER, 0.0), "face_set": (TEXT, "boundary"),
                     "forward": (NUMBER, None), "backward": (NUMBER, None), "lateral": (NUMBER, None),
                     "form": (TEXT, "direction")}
MATERIALS = {"st_venant_kirchhoff": StVenantKirchhoff, "neo_hookean": NeoHookean}
PROFILE = {"z": ("a list of numbers", REQUIRED), "width": ("a list of numbers", None),
           "height": ("a list of numbers", None), "radius": ("a list of numbers", None)}
# Per body shape: the [body] keys it requires, the ones it takes besides, and its profile's columns.
BODY_SHAPES = {
    "box": {"required": ("length", "width", "height", "divisions"), "optional": ("profile",),
            "profile": ("width", "height")},
    "round": {"required": ("length", "radius", "divisions"), "optional": ("profile",), "profile": ("radius",)},
    "file": {"required": ("file",), "optional": (), "profile": ()},
}


@dataclass
class Config:
    """A validated configuration: the model objects and the run and output options."""

    title: str
    body: HexMesh
    material: object
    floor: RoughPlane | None
    loads: list
    labels: list[str]
    simulation: dict
    run: dict
    output: dict
    source: dict = field(repr=False, default_factory=dict)
    obstacles: list = field(default_factory=list)

    def simulation_object(self) -> Simulation:
        return Simulation(self.body, self.material, self.floor, self.loads, **self.simulation,
                          obstacles=self.obstacles)

    def run_simulation(self, progress: bool = False, out=None):
        """Run the configured simulation (the run options of ``[run]``), as ``elastoslide run`` does.

        Parameters
        ----------
        progress : bool
            Show a tqdm progress bar.
        out : str or Path, optional
            HDF5 results file written during the run (see :meth:`Simulation.run`).

        Returns
        -------
        Results
        """
        return self.simulation_object().run(**self.run, progress=progress, out=out)

    def programs(self) -> dict:
        """Label -> time program of each load driven by one (for the program figure)."""
        out = {}
        for label, load in zip(self.labels, self.loads):
            program = getattr(load, "program", None)
            if program is not None:
                out[label] = program
        return out


def load_config(path) -> Config:
    """Read and validate a TOML configuration file (ConfigError naming the problem)."""
    return parse_config(read_toml(path), str(path))


def read_toml(path, what: str = "configuration") -> dict:
    """The parsed TOML file `path` (ConfigError if it is missing or not TOML)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such {what} file")
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: not valid TOML: {error}") from None


def parse_config(data: dict, source: str = "config") -> Config:
    """Validate a configuration dictionary (the parsed TOML) and build its objects."""
    top = checked(data, SCHEMA[""], source)
    body = checked(top["body"], SCHEMA["body"], f"{source}: body")
    material = checked(top["material"], SCHEMA["material"], f"{source}: material")
    run = checked(top["run"], SCHEMA["run"], f"{source}: run")
    output = checked(top["output"], SCHEMA["output"], f"{source}: output")
    where = f"{source}: "
    law = MATERIALS.get(material["model"])
    if law is None:
        raise ConfigError(f"{where}material.model must be one of {sorted(MATERIALS)}, got {material['model']!r}")
    floor = None
    if top["floor"] is not None:
        f = checked(top["floor"], SCHEMA["floor"], f"{source}: floor")
        floor = guarded(lambda: RoughPlane(**f), f"{where}floor")
    if not isinstance(top["loads"], list):
        raise ConfigError(f"{where}loads must be a list of tables ([[loads]]), got {top['loads']!r}")
    loads, labels = [], []
    for k, entry in enumerate(top["loads"]):
        load, label = make_load(entry, f"{where}loads[{k}]")
        loads.append(load)
        labels.append(label)
    if not isinstance(top["obstacles"], list):
        raise ConfigError(f"{where}obstacles must be a list of tables ([[obstacles]]), got {top['obstacles']!r}")
    obstacles = [make_obstacle(entry, f"{where}obstacles[{k}]") for k, entry in enumerate(top["obstacles"])]
    config = Config(
        title=top["title"],
        body=make_body(body, source),
        material=guarded(lambda: law(young=material["young"], poisson=material["poisson"],
                                     density=material["density"]), f"{where}material"),
        floor=floor, loads=loads, labels=labels,
        simulation={key: run[key] for key in ("gravity", "element", "integrator", "alpha", "rho_infinity")},
        run={key: run[key] for key in ("t_end", "tolerance", "dt", "adaptive", "output_interval")},
        output=output, source=data, obstacles=obstacles)
    guarded(config.simulation_object, source)  # the loads' sections and sets, the integrator: against the body
    return config


def make_obstacle(entry, where: str):
    """An obstacle from its ``[[obstacles]]`` table (ConfigError naming the key)."""
    if not isinstance(entry, dict) or entry.get("type") not in OBSTACLES:
        kind = entry.get("type") if isinstance(entry, dict) else entry
        raise ConfigError(f"{where}.type must be one of {sorted(OBSTACLES)}, got {kind!r}")
    make, shape = OBSTACLES[entry["type"]]
    friction = checked({k: v for k, v in entry.items() if k in OBSTACLE_FRICTION}, OBSTACLE_FRICTION, where)
    keys = checked({k: v for k, v in entry.items() if k != "type" and k not in OBSTACLE_FRICTION}, shape, where)
    return guarded(lambda: make(**keys, **friction), where)


def make_body(body: dict, source: str) -> HexMesh:
    """The body of a checked ``[body]`` table: its shape's keys, then the mesh (ConfigError naming the key)."""
    where = f"{source}: body"
    shape = BODY_SHAPES.get(body["shape"])
    if shape is None:
        raise ConfigError(f"{where}.shape must be one of {', '.join(BODY_SHAPES)}, got {body['shape']!r}")
    for key in shape["required"]:
        if body[key] is None and not (body["profile"] is not None and key in shape["profile"]):
            raise ConfigError(f"{where}: missing key {key!r} ({SCHEMA['body'][key][0]}) for shape = {body['shape']!r}")
    given = {key for key, value in body.items() if value is not None and key != "shape"}
    extra = sorted(given - set(shape["required"]) - set(shape["optional"]))
    if body["profile"] is not None:
        extra = [key for key in extra if key not in shape["profile"]]  # the profile replaces them
        both = [key for key in shape["profile"] if body[key] is not None]
        if both:
            raise ConfigError(f"{where}: give the section as {' and '.join(shape['profile'])} or as profile, "
                              f"not both (remove {', '.join(both)})")
    if extra:
        raise ConfigError(f"{where}: key {extra[0]!r} does not apply to shape = {body['shape']!r} "
                          f"(it takes {', '.join(shape['required'] + shape['optional'])})")
    if body["shape"] == "file":
        path = Path(body["file"])
        if not path.is_absolute() and Path(source).is_file():
            path = Path(source).parent / path  # relative to the configuration file
        return guarded(lambda: read_mesh(path), where)
    divisions = body["divisions"]
    if not (isinstance(divisions, list) and len(divisions) == 3 and all(type(d) is int for d in divisions)):
        raise ConfigError(f"{where}.divisions must be a list of three integers, got {divisions!r}")
    profile = None if body["profile"] is None else profile_function(body["profile"], shape["profile"],
                                                                    f"{where}.profile")
    if body["shape"] == "box":
        return guarded(lambda: Beam(body["length"], body["width"], body["height"], tuple(divisions), profile), where)
    return guarded(lambda: RoundBeam(body["length"], body["radius"], tuple(divisions), profile), where)


def profile_function(table: dict, columns: tuple[str, ...], where: str):
    """The section profile of a ``[body.profile]`` table: `columns` (the shape's: width and
    height, or radius) at the stations `z`, linear between them (constant beyond), as a callable
    of the section positions."""
    p = checked(table, PROFILE, where)
    z = p["z"]
    if not z or any(b <= a for a, b in zip(z, z[1:])):
        raise ConfigError(f"{where}.z must be increasing positions along the body [m], got {z!r}")
    for key in PROFILE:
        if key != "z" and (p[key] is None) == (key in columns):
            raise ConfigError(f"{where}: {'missing key' if p[key] is None else 'key'} {key!r} "
                              f"({'required' if p[key] is None else 'does not apply'} for a profile of "
                              f"{' and '.join(columns)})")
        if p[key] is not None and len(p[key]) != len(z):
            raise ConfigError(f"{where}.{key} must have one value per z ({len(z)}), got {len(p[key])}")

    def profile(positions):
        values = tuple(np.interp(positions, z, p[c]) for c in columns)
        return values if len(columns) > 1 else values[0]

    return profile


def checked(table, schema: dict, where: str) -> dict:
    """`table` with defaults filled in; ConfigError for unknown, missing or mistyped keys."""
    if not isinstance(table, dict):
        raise ConfigError(f"{where} must be a table, got {table!r}")
    unknown = sorted(set(table) - set(schema))
    if unknown:
        raise UnknownKey(f"{where}: unknown key {unknown[0]!r} (known: {', '.join(sorted(schema))})")
    out = {}
    for key, (kind, default) in schema.items():
        if key not in table:
            if default is REQUIRED:
                raise ConfigError(f"{where}: missing key {key!r} ({kind})")
            out[key] = default
            continue
        value = table[key]
        if not matches(value, kind):
            raise ConfigError(f"{where}: {key} must be {kind}, got {value!r}")
        out[key] = value
    return out


def matches(value, kind: str) -> bool:
    if kind == NUMBER:
        return isinstance(value, Real) and not isinstance(value, bool) and math.isfinite(value)
    if kind == TEXT:
        return isinstance(value, str)
    if kind == FLAG:
        return isinstance(value, bool)
    if kind == TABLE:
        return isinstance(value, dict)
    if kind == "a list of numbers":
        return isinstance(value, list) and all(matches(v, NUMBER) for v in value)
    return True  # lists of tables, programs: checked where they are built


def guarded(make, where: str):
    """make(), with a core ValueError reported under the key `where`."""
    try:
        return make()
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(f"{where}: {error}") from None


def make_load(entry, where: str):
    if not isinstance(entry, dict) or "type" not in entry:
        raise ConfigError(f"{where} must be a table with a 'type' ({', '.join(LOADS)})")
    kind = entry["type"]
    if not isinstance(kind, str) or kind not in LOADS:
        raise ConfigError(f"{where}.type must be one of {', '.join(LOADS)}, got {kind!r}")
    rest = {k: v for k, v in entry.items() if k not in ("type", "label")}
    label = entry.get("label", f"{kind} {where.rsplit('[', 1)[-1].rstrip(']')}")
    if not isinstance(label, str):
        raise ConfigError(f"{where}.label must be a string, got {label!r}")
    p = checked(rest, LOADS[kind], where)
    if kind == "end_torque":
        load = guarded(lambda: EndTorque(p["end"], make_program(p["moment"], f"{where}.moment"), p["follower"]), where)
    elif kind == "section_torque":
        load = guarded(lambda: SectionTorque(p["z"], make_program(p["moment"], f"{where}.moment"), p["follower"]),
                       where)
    elif kind == "nodal_force":
        load = guarded(lambda: NodalForce(p["nodes"], p["force"], make_program(p["factor"], f"{where}.factor")),
                       where)
    else:
        load = guarded(lambda: ActiveMoment(make_field(p["moment"], f"{where}.moment"), p["axis"]), where)
    return load, label


def make_program(spec, where: str):
    """A time program from a number or a program table."""
    if matches(spec, NUMBER):
        return pg.as_program(float(spec), where)
    if not isinstance(spec, dict) or "type" not in spec:
        raise ConfigError(f"{where} must be a number or a program table with a 'type' ({', '.join(PROGRAMS)})")
    kind = spec["type"]
    if not isinstance(kind, str) or kind not in PROGRAMS:
        raise ConfigError(f"{where}.type must be one of {', '.join(PROGRAMS)}, got {kind!r}")
    p = checked({k: v for k, v in spec.items() if k != "type"}, PROGRAMS[kind], where)
    build = {
        "constant": lambda: pg.as_program(float(p["value"]), where),
        "piecewise_linear": lambda: pg.PiecewiseLinear(p["times"], p["values"]),
        "trapezoid": lambda: pg.Trapezoid(p["rise"], p["hold"], p["fall"], p["start"], p["amplitude"]),
        "pulse_train": lambda: pg.PulseTrain(make_program(p["pulse"], f"{where}.pulse"), p["period"],
                                             whole(p["count"], f"{where}.count")),
        "sine": lambda: pg.Sine(p["amplitude"], p["period"], p["phase"]),
        "sum": lambda: pg.Sum(*[make_program(t, f"{where}.terms[{i}]") for i, t in enumerate(terms(p, where))]),
        "scaled": lambda: pg.Scaled(make_program(p["program"], f"{where}.program"), p["factor"], p["shift"]),
    }[kind]
    return guarded(build, where)


def make_field(spec, where: str):
    """An active moment field: a program (uniform along the body) or a travelling wave."""
    if isinstance(spec, dict) and spec.get("type") == "travelling_wave":
        p = checked({k: v for k, v in spec.items() if k != "type"}, WAVE, where)
        return guarded(lambda: pg.TravellingWave(p["amplitude"], p["period"], p["wavelength"], p["phase"],
                                                 make_program(p["envelope"], f"{where}.envelope")), where)
    return make_program(spec, where)


def whole(value, where: str) -> int:
    if float(value) != int(value):
        raise ConfigError(f"{where} must be a whole number, got {value!r}")
    return int(value)


def terms(p: dict, where: str) -> list:
    if not isinstance(p["terms"], list) or not p["terms"]:
        raise ConfigError(f"{where}.terms must be a non-empty list of programs")
    return p["terms"]
