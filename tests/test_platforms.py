"""The same doubles on every platform: the FMUs' Linux x86-64, Windows x86-64 (under wine) and
Linux aarch64 (under qemu-user) binaries, run through the same scripted C host
(tests/c_host/script_host.c, cross-built with mingw-w64 and aarch64 gcc), print the same text:
every status, every logged message and every value as the bits of its double.

Sessions, in FMI 2.0 and FMI 3.0 for both FMUs: co-simulation torque-driven at the defaults and
in forward flight (flightSpeed 3 m/s, wingChord 0.07 m), prescribed speed, FMU states saved,
serialised (the blob's bytes hashed), restored and stepped again, model-exchange derivatives at
random points, the arrays after Configuration Mode (FMI 3.0), the vehicle coupled with the
drive (both standards, and a 2.0 FMU with a 3.0 one), and seeded random call sequences with
bad values and calls in wrong states. Then the C session hosts of scripts/memcheck.sh
(session_host.c, session_host3.c: FMU states, the error and terminated states, reset, model
exchange, instantiate/free churn) on each platform.

Needs the FMUs built with `cargo run --release -p packaging -- --platforms all` and the tools
of scripts/setup-cross.sh; without them the tests skip, unless PLATFORMS_REQUIRED=1 (as in
scripts/test.sh), when they fail."""

import os
import pathlib
import random
import shutil
import struct
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parent.parent
C_HOST = ROOT / "tests" / "c_host"
FMU_DIR = ROOT / "target" / "fmu"
SUMMARY = ROOT / "target" / "platforms" / "summary.txt"
REQUIRED = os.environ.get("PLATFORMS_REQUIRED") == "1"
AARCH64_SYSROOT = "/usr/aarch64-linux-gnu"

# platform -> (FMI 2.0 directory, FMI 3.0 directory, file extension)
PLATFORMS = {
    "x86_64-linux": ("linux64", "x86_64-linux", "so"),
    "x86_64-windows": ("win64", "x86_64-windows", "dll"),
    "aarch64-linux": ("aarch64-linux", "aarch64-linux", "so"),
}
TOOLS = {
    "x86_64-windows": ["x86_64-w64-mingw32-gcc", "wine"],
    "aarch64-linux": ["aarch64-linux-gnu-gcc", "qemu-aarch64"],
}


def unavailable(why):
    if REQUIRED:
        pytest.fail(why + " (PLATFORMS_REQUIRED=1)")
    pytest.skip(why)


def h(x):
    """A double as the 16 hex digits of its bits (what script_host reads)."""
    return struct.pack(">d", x).hex()


# ---------------------------------------------------------------------------------------------
# The hosts and the binaries


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("platforms")


@pytest.fixture(scope="module")
def hosts(work):
    """platform -> a function running script_host (or a session host) there."""
    for p, tools in TOOLS.items():
        missing = [t for t in tools if shutil.which(t) is None]
        if missing:
            unavailable(f"{p} needs {', '.join(missing)} (bash scripts/setup-cross.sh)")
    cflags = ["-O1", "-Wall", "-Wextra", "-Werror"]
    sources = ["script_host", "session_host", "session_host3"]
    runners = {}
    for p in PLATFORMS:
        d = work / p
        d.mkdir()
        if p == "x86_64-linux":
            cc, ldflags, suffix = "gcc", ["-ldl"], ""
        elif p == "x86_64-windows":
            cc, ldflags, suffix = "x86_64-w64-mingw32-gcc", [], ".exe"
            # The test-only bcryptprimitives.dll beside the hosts (tests/c_host/wine/).
            subprocess.run(
                [cc, *cflags, "-shared", "-o", d / "bcryptprimitives.dll",
                 C_HOST / "wine" / "bcryptprimitives.c", "-ladvapi32"], check=True)
        else:
            cc, ldflags, suffix = "aarch64-linux-gnu-gcc", ["-ldl"], ""
        for s in sources:
            subprocess.run([cc, *cflags, "-o", d / (s + suffix), C_HOST / f"{s}.c", *ldflags],
                           check=True)
        runners[p] = Runner(p, d, suffix)
    return runners


class Runner:
    """Runs a host program of one platform: natively, under wine or under qemu-aarch64."""

    def __init__(self, platform, directory, suffix):
        self.platform, self.dir, self.suffix = platform, directory, suffix
        self.env = dict(os.environ)
        if platform == "x86_64-windows":
            prefix = ROOT / "target" / "wine"
            prefix.mkdir(parents=True, exist_ok=True)
            self.env.update(WINEPREFIX=str(prefix), WINEDEBUG="-all", WINEARCH="win64")

    def path_arg(self, path):
        # wine maps the Unix root to drive Z:.
        if self.platform == "x86_64-windows":
            return "Z:" + str(path).replace("/", "\\")
        return str(path)

    def run(self, program, args, timeout=600):
        exe = self.dir / (program + self.suffix)
        if self.platform == "x86_64-windows":
            cmd = ["wine", str(exe)]
        elif self.platform == "aarch64-linux":
            cmd = ["qemu-aarch64", "-L", AARCH64_SYSROOT, str(exe)]
        else:
            cmd = [str(exe)]
        r = subprocess.run(cmd + [a if isinstance(a, str) else self.path_arg(a) for a in args],
                           capture_output=True, text=True, timeout=timeout, env=self.env,
                           cwd=self.dir)
        return r.returncode, r.stdout.replace("\r\n", "\n"), r.stderr


class Fmu:
    """One packaged FMU (FMI 2.0 or 3.0): its description and its binary per platform."""

    def __init__(self, path, work):
        self.path = path
        self.md = read_model_description(str(path))
        self.standard = 3 if self.md.fmiVersion.startswith("3") else 2
        self.id = self.md.coSimulation.modelIdentifier
        self.token = self.md.guid
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.libs = {}
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            for p, (dir2, dir3, ext) in PLATFORMS.items():
                member = f"binaries/{dir3 if self.standard == 3 else dir2}/{self.id}.{ext}"
                if member not in names:
                    unavailable(f"{path} has no {member}: build with "
                                "`cargo run --release -p packaging -- --platforms all`")
                out = work / f"fmi{self.standard}" / p
                out.mkdir(parents=True, exist_ok=True)
                z.extract(member, out)
                self.libs[p] = out / member

    def vr(self, name):
        return self.vars[name].valueReference

    def outputs(self):
        """The scalar Float64/Real outputs' value references."""
        return [v.valueReference for v in self.md.modelVariables
                if v.causality == "output" and v.type in ("Real", "Float64") and not v.dimensions]

    def states(self):
        return [d.variable for d in self.md.derivatives]

    def arrays(self):
        return [v for v in self.md.modelVariables if v.dimensions]


@pytest.fixture(scope="module")
def fmus(work):
    found = {}
    for std, d in [(2, FMU_DIR), (3, FMU_DIR / "fmi3")]:
        for name in ["FlappingWing", "DcMotorDrive"]:
            path = d / f"{name}.fmu"
            if not path.is_file():
                unavailable(f"{path} is missing: run `cargo run --release -p packaging`")
            found[(name, std)] = Fmu(path, work)
    return found


# ---------------------------------------------------------------------------------------------
# The scripts


def instantiate(fmu, kind="cs", name="fmu"):
    return f"i{fmu.standard} {kind} {name} {fmu.token}"


def cs_session(fmu, steps, setup=(), config=()):
    """Instantiate, Configuration Mode with `config` (FMI 3.0), initialise with `setup`, then
    `steps` doSteps of 1 ms reading every scalar output."""
    lines = [instantiate(fmu)]
    if config:
        lines += ["config", *config, "exit_config"]
    lines += [f"init - {h(0.0)} -", *setup, "exit_init"]
    outs = " ".join(map(str, fmu.outputs()))
    lines.append(f"steps {steps} {h(0.0)} {h(1e-3)} {outs}")
    return lines


def vehicle_scripts(fmu):
    v = fmu.vr
    outs = " ".join(map(str, fmu.outputs()))
    scripts = {
        "defaults": cs_session(fmu, 2000),
        "forward_flight": cs_session(
            fmu, 1000, setup=[f"set_real {v('flightSpeed')} {h(3.0)}",
                              f"set_real {v('wingChord')} {h(0.07)}"]),
        "prescribed": cs_session(fmu, 700, setup=[f"set_bool {v('prescribedSpeed')} 1"]),
        "fmu_state": cs_session(fmu, 300) + [
            "get_state", "serialize",
            f"steps 200 {h(0.3)} {h(1e-3)} {outs}",
            "deserialize", "set_state",
            f"steps 200 {h(0.3)} {h(1e-3)} {outs}",
            "free_state", "reset", f"init - {h(0.0)} -", "exit_init",
            f"steps 50 {h(0.0)} {h(1e-3)} {outs}", "terminate", "free",
        ],
        "model_exchange": me_session(fmu, [("crankTorque", 0.0, 0.2)]),
    }
    if fmu.standard == 3:
        arrays = [f"get_array {a.valueReference} 7" for a in fmu.arrays()]
        scripts["arrays"] = cs_session(
            fmu, 100, config=[f"set_u64 {v('strips')} 7"]) + arrays + ["free"]
    return scripts


def me_session(fmu, inputs, points=40, seed=7):
    """Model exchange: initialisation, then at seeded random (time, states, inputs) the
    derivatives and every output."""
    rng = random.Random(seed)
    states = fmu.states()
    outs = " ".join(map(str, fmu.outputs()))
    lines = [instantiate(fmu, "me"), f"init - {h(0.0)} -", "exit_init", "discrete", "cont"]
    lines.append(f"get_states {len(states)}")
    for k in range(points):
        x = [rng.uniform(-10.0, 10.0) if i == 0 else rng.uniform(0.0, 60.0)
             for i in range(len(states))]
        lines.append(f"time {h(0.01 * (k + 1))}")
        lines.append(f"states {len(x)} " + " ".join(h(xi) for xi in x))
        for name, lo, hi in inputs:
            lines.append(f"set_real {fmu.vr(name)} {h(rng.uniform(lo, hi))}")
        lines += [f"derivs {len(states)}", f"get_real {outs}", "completed"]
    return lines + ["terminate", "free"]


def drive_scripts(fmu):
    return {
        "defaults": cs_session(fmu, 2000),
        "model_exchange": me_session(fmu, [("crankSpeed", 0.0, 40.0), ("throttle", 0.0, 1.0)]),
    }


def coupled_script(wing, drive):
    """The vehicle (library 0) driven by the drive (library 1), Jacobi, 1 ms, 1500 steps."""
    lines = []
    for k, f in enumerate([wing, drive]):
        lines += [f"use {k}", instantiate(f, name=f.id), f"init - {h(0.0)} -"]
        if f is wing:
            lines.append(f"set_real {wing.vr('crankSpeedStart')} {h(0.0)}")
        lines.append("exit_init")
    lines += [
        f"link 1 {drive.vr('crankTorque')} 0 {wing.vr('crankTorque')}",
        f"link 0 {wing.vr('crankSpeed')} 1 {drive.vr('crankSpeed')}",
        f"cosim 1500 {h(0.0)} {h(1e-3)}",
        "use 0", f"get_real {' '.join(map(str, wing.outputs()))}",
        "use 1", f"get_real {' '.join(map(str, drive.outputs()))}",
    ]
    return lines


BAD = [float("nan"), float("inf"), -float("inf"), -1.0, 0.0, -0.0, 1e300, -1e-300]


def random_script(fmu, seed, sequences=30, length=40):
    """Seeded random call sequences on live instances: most start with a valid initialisation
    and go on with valid steps and inputs, mixed with calls in wrong states, values from BAD,
    unknown value references, odd step sizes, re-initialisations, FMU states and their blobs."""
    rng = random.Random(seed)
    reals = [v for v in fmu.md.modelVariables if v.type in ("Real", "Float64") and not v.dimensions]
    params = [v for v in reals if v.causality == "parameter" and v.start not in (None, "")]
    inputs = [v for v in reals if v.causality == "input"]
    outs = fmu.outputs()
    nx = len(fmu.states())

    def start_of(v):
        return float(v.start) if v.start not in (None, "") else 1.0

    def initialise(t):
        lines = [f"init {rng.choice(['-', '-', h(1e-6)])} {h(t)} -"]
        for v in rng.sample(params, rng.randrange(3)):
            lines.append(f"set_real {v.valueReference} {h(start_of(v) * rng.uniform(0.9, 1.1))}")
        return lines + ["exit_init"]

    ops = (["step"] * 10 + ["bad_step"] + ["input"] * 3 + ["bad_set"] + ["get"] * 3
           + ["state"] * 2 + ["blob"] + ["reinit"] + ["init"] + ["time"] + ["states"]
           + ["me_get"] + ["mode"] + ["logging"] + ["end"])
    lines = []
    for _ in range(sequences):
        kind = rng.choice(["cs", "cs", "me"])
        lines.append(instantiate(fmu, kind, name=f"r{seed}"))
        t = 0.0
        if rng.random() < 0.8:
            lines += initialise(t)
            if kind == "me":
                lines += ["discrete", "cont"]
        for _ in range(length):
            op = rng.choice(ops)
            if op == "step" and kind == "me":
                t += 1e-3
                lines += [f"time {h(t)}", f"derivs {nx}", "completed"]
            elif op == "step":
                lines.append(f"step {h(t)} {h(1e-3)}")
                t += 1e-3
            elif op == "bad_step":
                step = rng.choice([0.0, -1e-3, 1e-9, 0.02, float("nan"), float("inf")])
                start = t if rng.random() > 0.3 else t + rng.choice([0.5, -0.5])
                lines.append(f"step {h(start)} {h(step)}")
            elif op == "input" and inputs:
                v = rng.choice(inputs)
                lines.append(f"set_real {v.valueReference} {h(start_of(v) * rng.uniform(0.5, 1.5))}")
            elif op == "bad_set":
                v = rng.choice(reals)
                vr = v.valueReference if rng.random() > 0.2 else 99999
                lines.append(f"set_real {vr} {h(rng.choice(BAD))}")
            elif op == "get":
                lines.append(f"get_real {' '.join(map(str, rng.sample(outs, min(6, len(outs)))))}")
            elif op == "state":
                lines.append(rng.choice(["get_state", "get_state", "set_state", "free_state"]))
            elif op == "blob":
                lines.append(rng.choice(["serialize", "deserialize"]))
            elif op == "reinit":
                lines.append("reset")
                t = 0.0
                lines += initialise(t)
            elif op == "init":
                lines.append(f"init {rng.choice(['-', h(1e-300)])} {h(t)} "
                             f"{rng.choice(['-', h(t - 1.0)])}")
            elif op == "time":
                lines.append(f"time {h(rng.choice([t, t + 0.01, -1.0, float('nan')]))}")
            elif op == "states":
                x = [rng.uniform(-1.0, 30.0) for _ in range(nx)]
                lines.append(f"states {nx} " + " ".join(h(xi) for xi in x))
            elif op == "me_get":
                lines.append(f"{rng.choice(['derivs', 'get_states'])} {nx}")
            elif op == "mode":
                lines.append(rng.choice(["event", "cont", "discrete", "completed"]))
            elif op == "logging":
                lines.append(f"logging {rng.randrange(2)}")
            else:
                lines.append(rng.choice(["terminate", "reset"]))
        lines.append("free_state")
        lines.append("free")
    return lines


# ---------------------------------------------------------------------------------------------
# The comparison


def run_everywhere(hosts, libs, lines, work, name):
    """Runs the script on every platform; returns the Linux output after asserting that the
    others printed exactly the same."""
    script = work / f"{name}.txt"
    script.write_text("\n".join(lines) + "\n")
    outputs = {}
    for p, runner in hosts.items():
        rc, out, err = runner.run("script_host", [*[lib[p] for lib in libs], script])
        assert rc == 0, f"{name} on {p}: exit {rc}\n{err[-2000:]}"
        outputs[p] = out
    ref = outputs["x86_64-linux"]
    for p, out in outputs.items():
        if out != ref:
            a, b = ref.splitlines(), out.splitlines()
            i = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
            pytest.fail(f"{name}: {p} differs from x86_64-linux at line {i + 1}:\n"
                        f"  linux: {a[i][:300] if i < len(a) else '<end>'}\n"
                        f"  {p}: {b[i][:300] if i < len(b) else '<end>'}")
    values = sum(len(tok) == 16 for line in ref.splitlines() for tok in line.split()[1:])
    SUMMARY.parent.mkdir(parents=True, exist_ok=True)
    with open(SUMMARY, "a") as f:
        f.write(f"{name}: {len(ref.splitlines())} lines, {values} doubles, identical on "
                f"{', '.join(outputs)}\n")
    return ref


def step_blocks(out):
    """The step lines of each `steps` command of an output."""
    blocks, inside = [], False
    for line in out.splitlines():
        if line == "steps":
            blocks.append([])
            inside = True
        elif inside and line.startswith("step "):
            blocks[-1].append(line)
        elif not line.startswith("log "):
            inside = False
    return blocks


def statuses(out, command):
    return [int(line.split()[1]) for line in out.splitlines() if line.split()[:1] == [command]]


@pytest.fixture(scope="module", autouse=True)
def fresh_summary():
    if SUMMARY.exists():
        SUMMARY.unlink()


@pytest.mark.parametrize("standard", [2, 3])
def test_vehicle_sessions_give_the_same_doubles_everywhere(hosts, fmus, work, standard):
    fmu = fmus[("FlappingWing", standard)]
    for name, lines in vehicle_scripts(fmu).items():
        out = run_everywhere(hosts, [fmu.libs], lines, work, f"FlappingWing_fmi{standard}_{name}")
        step_lines = [line.split() for line in out.splitlines() if line.startswith("step ")]
        # Every step of the sessions succeeded (the random sequences test the refusals).
        assert all(s[2] == "0" for s in step_lines), name
        assert step_lines or name == "model_exchange", name
        if name == "fmu_state":
            # The 200 steps after the restored state repeat the 200 after it was saved.
            blocks = step_blocks(out)
            assert [len(b) for b in blocks] == [300, 200, 200, 50]
            assert blocks[1] == blocks[2]
        if name == "model_exchange":
            assert set(statuses(out, "derivs")) == {0}


@pytest.mark.parametrize("standard", [2, 3])
def test_drive_sessions_give_the_same_doubles_everywhere(hosts, fmus, work, standard):
    fmu = fmus[("DcMotorDrive", standard)]
    for name, lines in drive_scripts(fmu).items():
        out = run_everywhere(hosts, [fmu.libs], lines, work, f"DcMotorDrive_fmi{standard}_{name}")
        assert "step 1999 0" in out or name != "defaults"


@pytest.mark.parametrize("wing_std,drive_std", [(2, 2), (3, 3), (2, 3)])
def test_the_coupled_vehicle_gives_the_same_doubles_everywhere(hosts, fmus, work, wing_std,
                                                               drive_std):
    wing, drive = fmus[("FlappingWing", wing_std)], fmus[("DcMotorDrive", drive_std)]
    out = run_everywhere(hosts, [wing.libs, drive.libs], coupled_script(wing, drive), work,
                         f"coupled_fmi{wing_std}_fmi{drive_std}")
    last = [line.split() for line in out.splitlines() if line.startswith("step 1499")]
    assert last, "the coupled run ended early"
    # Each doStep printed its status last (FMI 3.0: after its four outputs).
    k1, k2 = (1 if wing_std == 2 else 5), (1 if drive_std == 2 else 5)
    tail = last[0][-(k1 + k2):]
    assert (tail[k1 - 1], tail[-1]) == ("0", "0"), "both FMUs stepped to the end"


@pytest.mark.parametrize("name", ["FlappingWing", "DcMotorDrive"])
@pytest.mark.parametrize("standard", [2, 3])
def test_random_call_sequences_behave_the_same_everywhere(hosts, fmus, work, name, standard):
    fmu = fmus[(name, standard)]
    out = run_everywhere(hosts, [fmu.libs], random_script(fmu, seed=1000 * standard + len(name)),
                         work, f"{name}_fmi{standard}_random")
    # The sequences did reach refusals (status 3) and successes.
    codes = [int(line.split()[1]) for line in out.splitlines()
             if len(line.split()) > 1 and line.split()[1].isdigit() and not line.startswith("log")]
    assert 0 in codes and 3 in codes


def memcheck_args(fmu):
    """The session hosts' arguments, as scripts/memcheck.sh computes them."""
    inp = next(v for v in fmu.md.modelVariables if v.causality == "input")
    if fmu.standard == 2:
        outs = [str(v.valueReference) for v in fmu.md.modelVariables if v.causality == "output"]
        return [fmu.token, str(inp.valueReference), str(inp.start), *outs]
    structural = next((str(v.valueReference) for v in fmu.md.modelVariables
                       if v.causality == "structuralParameter"), "-1")
    arrays = [str(a.valueReference) for a in fmu.arrays()]
    outs = [str(v.valueReference) for v in fmu.md.modelVariables
            if v.causality == "output" and not v.dimensions]
    return [fmu.token, str(inp.valueReference), str(inp.start), structural, str(len(arrays)),
            *arrays, *outs]


@pytest.mark.parametrize("platform", list(PLATFORMS))
def test_the_c_session_hosts_pass_on_every_platform(hosts, fmus, platform):
    runner = hosts[platform]
    for (name, standard), fmu in fmus.items():
        program = "session_host" if standard == 2 else "session_host3"
        rc, out, err = runner.run(program, [fmu.libs[platform], *memcheck_args(fmu)])
        assert rc == 0, f"{program} {name} on {platform}: exit {rc}\n{out[-1000:]}{err[-2000:]}"


@pytest.mark.parametrize("name", ["FlappingWing", "DcMotorDrive"])
@pytest.mark.parametrize("standard", [2, 3])
def test_the_multi_platform_fmus_validate_and_list_their_platforms(name, standard):
    from fmpy import supported_platforms
    from fmpy.validation import validate_fmu

    from conftest import binaries_in

    path = (FMU_DIR if standard == 2 else FMU_DIR / "fmi3") / f"{name}.fmu"
    if not path.is_file():
        unavailable(f"{path} is missing")
    with zipfile.ZipFile(path) as z:
        found = binaries_in(set(z.namelist()), name, fmi2=standard == 2)
    if len(found) < 3:
        unavailable(f"{path} was built without --platforms all")
    assert validate_fmu(str(path)) == []
    # fmpy's list knows the x86 names only (aarch64-linux is not among its platforms).
    assert set(supported_platforms(str(path))) == {"linux64", "win64"}
