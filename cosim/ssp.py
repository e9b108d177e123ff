"""The coupled vehicle's SSP package, read back: `target/ssp/FlappingVehicle.ssp` is written
by `cargo run --release -p packaging` from the one connection list in
`packaging/src/ssp/coupling.rs`; the masters, the campaigns and the tests take the components,
the connections, the start values and the default experiment from its `SystemStructure.ssd` and
its parameter sets (`.ssv`), never from a list of their own.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SSP = ROOT / "target" / "ssp" / "FlappingVehicle.ssp"

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


@dataclass(frozen=True)
class Connector:
    name: str
    kind: str  # input, output or parameter
    unit: str | None


@dataclass
class Component:
    name: str
    source: str  # path inside the package, e.g. resources/FlappingWing.fmu
    fmu: Path  # the FMU file, extracted from the package
    connectors: dict[str, Connector]
    #: Start values of the component's parameter sets, in file order.
    parameters: dict[str, float]


@dataclass
class System:
    path: Path
    name: str
    components: dict[str, Component]
    #: ((start element, start connector), (end element, end connector)), in file order.
    connections: list[tuple[tuple[str, str], tuple[str, str]]]
    start_time: float
    stop_time: float
    #: The fixed communication step of the default experiment (OSP annotation).
    step: float
    units: dict[str, dict[str, str]] = field(default_factory=dict)

    def parameters(self) -> dict[tuple[str, str], float]:
        """Every start value as (component, variable) -> value."""
        return {(c.name, k): v for c in self.components.values() for k, v in c.parameters.items()}


def _real(text: str) -> float:
    return float(text)


def _parameter_set(root: ET.Element) -> dict[str, float]:
    out = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        real = p.find("ssv:Real", NS)
        if real is None:
            raise ValueError(f"parameter {p.get('name')}: only Real parameters are supported")
        out[p.get("name")] = _real(real.get("value"))
    return out


def _cache_dir(path: Path) -> Path:
    """A directory per package content (its SHA-256), shared by the processes of a campaign."""
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    return Path(tempfile.gettempdir()) / f"flapping-ssp-{digest}"


def extract(path: Path) -> Path:
    """Extracts a zip (the package, or an FMU) once per content into a temporary directory,
    shared by all processes; returns it."""
    d = _cache_dir(path)
    if not (d / ".complete").exists():
        tmp = Path(tempfile.mkdtemp(prefix=d.name + ".", dir=d.parent))
        with zipfile.ZipFile(path) as z:
            z.extractall(tmp)
        (tmp / ".complete").write_text("")
        try:
            os.rename(tmp, d)
        except OSError:  # another process was first
            import shutil

            shutil.rmtree(tmp, ignore_errors=True)
    return d


def read(path: Path | str = SSP) -> System:
    """Reads an SSP package (a .ssp zip, or a directory holding SystemStructure.ssd)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist (build it with `cargo run --release -p packaging`)")
    base = path if path.is_dir() else extract(path)
    ssd = ET.parse(base / "SystemStructure.ssd").getroot()
    system = ssd.find("ssd:System", NS)
    components = {}
    for c in system.iterfind("ssd:Elements/ssd:Component", NS):
        connectors = {}
        for k in c.iterfind("ssd:Connectors/ssd:Connector", NS):
            real = k.find("ssc:Real", NS)
            connectors[k.get("name")] = Connector(k.get("name"), k.get("kind"), None if real is None else real.get("unit"))
        params: dict[str, float] = {}
        for b in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            if b.get("source") is not None:
                params.update(_parameter_set(ET.parse(base / b.get("source")).getroot()))
            else:
                inline = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
                if inline is not None:
                    params.update(_parameter_set(inline))
        components[c.get("name")] = Component(c.get("name"), c.get("source"), base / c.get("source"), connectors, params)
    connections = []
    for c in system.iterfind("ssd:Connections/ssd:Connection", NS):
        a, b = (c.get("startElement"), c.get("startConnector")), (c.get("endElement"), c.get("endConnector"))
        for el, con in (a, b):
            if el not in components or con not in components[el].connectors:
                raise ValueError(f"connection {a} -> {b}: no connector {el}.{con}")
        connections.append((a, b))
    exp = ssd.find("ssd:DefaultExperiment", NS)
    fixed = exp.find("ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    if fixed is None:
        raise ValueError(f"{path}: the default experiment has no fixed step (osp:FixedStepAlgorithm)")
    units = {
        u.get("name"): dict(u.find("ssc:BaseUnit", NS).attrib)
        for u in ssd.iterfind("ssd:Units/ssc:Unit", NS)
    }
    return System(
        path=path,
        name=ssd.get("name"),
        components=components,
        connections=connections,
        start_time=_real(exp.get("startTime", "0")),
        stop_time=_real(exp.get("stopTime")),
        step=_real(fixed.get("baseStepSize")),
        units=units,
    )


def with_start_values(path: Path | str, values: dict[str, float], out: Path | str) -> Path:
    """Writes a copy of the package `path` to `out` with the start values `values`
    ("component.variable" -> value, each already in one of the component's parameter sets)
    replaced, written in Python's shortest round-trip form (repr)."""
    path, out = Path(path), Path(out)
    system = read(path)
    by_file: dict[str, dict[str, float]] = {}
    ssd = ET.parse(extract(path) / "SystemStructure.ssd").getroot()
    for c in ssd.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
        for b in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            for key, v in values.items():
                comp, _, name = key.partition(".")
                if comp == c.get("name") and b.get("source") and name in system.components[comp].parameters:
                    by_file.setdefault(b.get("source"), {})[name] = v
    missing = set(values) - {f"{c}.{n}" for (c, n) in system.parameters()}
    if missing:
        raise KeyError(f"{sorted(missing)} are not start values of {path}")
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename in by_file:
                root = ET.fromstring(data)
                for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
                    if p.get("name") in by_file[item.filename]:
                        p.find("ssv:Real", NS).set("value", repr(float(by_file[item.filename][p.get("name")])))
                data = ET.tostring(root, xml_declaration=True, encoding="UTF-8")
            dst.writestr(item.filename, data)
    return out
