"""Bring your own FMU: a copy of the SSP package with one component's FMU replaced by a user's
(their motor, battery or drive model, any FMI 2.0 or 3.0 co-simulation FMU), its connectors,
connections and start values renamed to the new FMU's variables and checked against its
modelDescription.xml before anything runs:

    flapping-replace-component --fmu MyDrive.fmu --component motor \\
        --map crankTorque=shaftTorque --map crankSpeed=shaftSpeed --map throttle=dutyCycle \\
        [--ssp target/ssp/FlappingVehicle.ssp] --out target/ssp/byo/FlappingVehicle.ssp

`--map OLD=NEW` renames the component's connector OLD (and every connection and start value
naming it) to the FMU's variable NEW; a connector without a map keeps its name. Every
connector must then be a variable of the new FMU: a connection's start an output, its end an
input, a start value a parameter or an input, all Real (FMI 3.0: Float64), and a connected
variable must have the unit of the connector at the connection's other end. The error names
the connector, the variable and what does not match (missing, causality, type or unit).
The rest of the package (the other components, the experiment, the annotations) is copied as
it is; the new FMU goes to resources/<modelIdentifier>.fmu, the replaced one is dropped.

`check(system)` runs the same checks on a package's every component (the campaigns call it
before any run). docs/coupling.md has the worked example (tests/third_party/BrushedDcDrive).
"""

from __future__ import annotations

import argparse
import io
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from . import ssp

OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"

#: FMI variable types a Real connector can stand for (FMI 2.0 Real, FMI 3.0 Float64).
REAL_TYPES = ("Real", "Float64")


class ConnectorError(ValueError):
    """A connector that does not match its FMU; the message names it and why."""


def _description(fmu: Path):
    from .slave import model_description

    return model_description(fmu)


def _unit(v) -> str | None:
    """A variable's unit: its own, else its declared type's."""
    if getattr(v, "unit", None):
        return v.unit
    t = getattr(v, "declaredType", None)
    return getattr(t, "unit", None) or None


def _same_unit(a: str | None, b: str | None) -> bool:
    """Units equal; no unit and "1" are both dimensionless."""
    return (a or "1") == (b or "1")


def _variable(component: str, fmu: Path, connector: str, wanted: tuple[str, ...], unit: str | None,
              other: str | None):
    """The FMU variable `connector`, checked: causality in `wanted`, Real, and (when `other`
    names the connection's other end) the unit `unit`."""
    md = _description(fmu)
    v = {x.name: x for x in md.modelVariables}.get(connector)
    if v is None:
        raise ConnectorError(f"{component}.{connector}: {Path(fmu).name} has no variable {connector!r} "
                             f"(wanted: a Real with causality {' or '.join(wanted)}"
                             f"{f', unit {unit!r}' if other else ''}; rename it with --map {connector}=<variable>)")
    if v.causality not in wanted:
        raise ConnectorError(f"{component}.{connector}: causality {v.causality!r} in {Path(fmu).name}, "
                             f"wanted {' or '.join(wanted)}" + (f" (connected to {other})" if other else ""))
    if v.type not in REAL_TYPES:
        raise ConnectorError(f"{component}.{connector}: type {v.type} in {Path(fmu).name}, wanted Real")
    if other is not None and not _same_unit(_unit(v), unit):
        raise ConnectorError(f"{component}.{connector}: unit {_unit(v)!r} in {Path(fmu).name}, but {other} "
                             f"has unit {unit!r}")
    return v


def _roles(system: ssp.System, component: str) -> dict[str, tuple[tuple[str, ...], str | None, str | None]]:
    """Each connector of `component`: (wanted causalities, the other end's unit, the other
    end's name), from the connections; start values and other connectors: parameter or input."""
    out: dict[str, tuple[tuple[str, ...], str | None, str | None]] = {}
    for (a, an), (b, bn) in system.connections:
        if a == component:
            out[an] = (("output",), system.components[b].connectors[bn].unit, f"{b}.{bn}")
        if b == component:
            out[bn] = (("input",), system.components[a].connectors[an].unit, f"{a}.{an}")
    for name in list(system.components[component].connectors) + list(system.components[component].parameters):
        out.setdefault(name, (("parameter", "input"), None, None))
    return out


def check(system: ssp.System) -> None:
    """Every connector and start value of every component against its FMU's description:
    raises ConnectorError naming the first that does not match."""
    for name, c in system.components.items():
        for connector, (wanted, unit, other) in _roles(system, name).items():
            v = _variable(name, c.fmu, connector, wanted, unit, other)
            own = c.connectors.get(connector)
            if own is not None and own.unit is not None and not _same_unit(own.unit, _unit(v)):
                raise ConnectorError(f"{name}.{connector}: unit {_unit(v)!r} in {Path(c.fmu).name}, but the "
                                     f"package's connector has unit {own.unit!r}")


def _kind(causality: str) -> str:
    return {"input": "input", "output": "output"}.get(causality, "parameter")


def _unit_element(md, name: str) -> ET.Element:
    """An ssc:Unit for the unit `name` from the FMU's unit definitions."""
    u = ET.Element(f"{{{ssp.NS['ssc']}}}Unit", {"name": name})
    base = ET.SubElement(u, f"{{{ssp.NS['ssc']}}}BaseUnit")
    for d in getattr(md, "unitDefinitions", []) or []:
        if d.name == name and d.baseUnit is not None:
            for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset"):
                x = getattr(d.baseUnit, k, None)
                if x not in (None, 0, 0.0) and not (k == "factor" and x == 1.0):
                    base.set(k, repr(x) if isinstance(x, float) else str(x))
    return u


def replace_component(package: Path | str, component: str, fmu: Path | str, mapping: dict[str, str],
                      out: Path | str) -> Path:
    """Writes `out`: `package` with `component`'s FMU replaced by `fmu`, its connectors renamed
    by `mapping` (old -> new) and checked; returns `out`. Raises ConnectorError (nothing written)."""
    package, fmu, out = Path(package), Path(fmu), Path(out)
    system = ssp.read(package)
    if component not in system.components:
        raise ConnectorError(f"{package.name} has no component {component!r} (it has {list(system.components)})")
    old = system.components[component]
    unknown = sorted(set(mapping) - set(old.connectors) - set(old.parameters))
    if unknown:
        raise ConnectorError(f"--map names {unknown}, which are not connectors of {component} "
                             f"(they are {list(old.connectors)})")
    md = _description(fmu)
    identifier = (md.coSimulation.modelIdentifier if md.coSimulation is not None else None)
    if identifier is None:
        raise ConnectorError(f"{fmu.name}: not a co-simulation FMU")
    source = f"resources/{identifier}.fmu"
    if any(c.source == source and n != component for n, c in system.components.items()):
        raise ConnectorError(f"{source} is already another component's FMU")
    rename = {k: mapping.get(k, k) for k in list(old.connectors) + list(old.parameters)}
    roles = _roles(system, component)
    variables = {}
    for name, (wanted, unit, other) in roles.items():
        variables[name] = _variable(component, fmu, rename[name], wanted, unit, other)

    for prefix, uri in {**ssp.NS, "oms": OMS}.items():
        ET.register_namespace(prefix, uri)
    base = ssp.extract(package)
    ssd = ET.parse(base / "SystemStructure.ssd").getroot()
    ns = ssp.NS
    el = next(c for c in ssd.iterfind("ssd:System/ssd:Elements/ssd:Component", ns) if c.get("name") == component)
    replaced_source = el.get("source")
    el.set("source", source)
    for k in el.iterfind("ssd:Connectors/ssd:Connector", ns):
        v = variables[k.get("name")]
        k.set("name", v.name)
        k.set("kind", _kind(v.causality))
        for child in list(k):
            k.remove(child)
        real = ET.SubElement(k, f"{{{ns['ssc']}}}Real")
        if _unit(v):
            real.set("unit", _unit(v))
    for c in ssd.iterfind("ssd:System/ssd:Connections/ssd:Connection", ns):
        for end in ("start", "end"):
            if c.get(f"{end}Element") == component:
                c.set(f"{end}Connector", rename[c.get(f"{end}Connector")])
    units = ssd.find("ssd:Units", ns)
    have = {u.get("name") for u in units.iterfind("ssc:Unit", ns)} if units is not None else set()
    for v in variables.values():
        u = _unit(v)
        if u and u not in have:
            if units is None:
                units = ET.Element(f"{{{ns['ssd']}}}Units")
                ssd.insert(list(ssd).index(ssd.find("ssd:DefaultExperiment", ns)), units)
            units.append(_unit_element(md, u))
            have.add(u)
    sets = [b.get("source") for b in el.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", ns) if b.get("source")]
    for b in el.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", ns):
        for p in b.iterfind("ssv:Parameters/ssv:Parameter", ns):
            p.set("name", rename[p.get("name")])
    ssd.set("generationTool", f"flapping-replace-component (cosim/byo.py), from {ssd.get('generationTool', 'a package')}")
    ET.indent(ssd, space="  ")
    files: dict[str, bytes] = {"SystemStructure.ssd": ET.tostring(ssd, xml_declaration=True, encoding="UTF-8")}
    with zipfile.ZipFile(package) as src:
        for item in src.infolist():
            if item.filename in files:
                continue
            if item.filename == replaced_source and not any(
                    c.source == replaced_source for n, c in system.components.items() if n != component):
                continue
            data = src.read(item)
            if item.filename in sets:
                root = ET.fromstring(data)
                for p in root.iterfind("ssv:Parameters/ssv:Parameter", ns):
                    p.set("name", rename[p.get("name")])
                data = ET.tostring(root, xml_declaration=True, encoding="UTF-8")
            files[item.filename] = data
    files[source] = fmu.read_bytes()
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as dst:
        for name, data in files.items():
            dst.writestr(name, data)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(buf.getvalue())
    check(ssp.read(out))
    return out


def parse_map(items: list[str]) -> dict[str, str]:
    out = {}
    for item in items:
        a, sep, b = item.partition("=")
        if not sep or not a or not b:
            raise SystemExit(f"--map {item!r}: expected OLD=NEW")
        out[a] = b
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="flapping-replace-component", description=__doc__.split("\n\n")[0])
    ap.add_argument("--ssp", type=Path, default=ssp.SSP, help="the package (default target/ssp/FlappingVehicle.ssp)")
    ap.add_argument("--component", default="motor", help="the component to replace (default motor)")
    ap.add_argument("--fmu", type=Path, required=True, help="the user's FMU")
    ap.add_argument("--map", action="append", default=[], metavar="OLD=NEW",
                    help="connector OLD becomes the FMU's variable NEW (repeatable)")
    ap.add_argument("--out", type=Path, required=True, help="the new package (.ssp)")
    a = ap.parse_args(argv)
    try:
        print(replace_component(a.ssp, a.component, a.fmu, parse_map(a.map), a.out))
    except ConnectorError as e:
        print(f"flapping-replace-component: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
