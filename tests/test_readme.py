"""The README's commands work as written.

- Every ```python block of README.md runs, each in a fresh interpreter in an empty temporary
  directory that holds only `target/fmu` (a link to the FMUs `cargo run --release -p
  packaging` builds); a block that raises or crashes fails the test with its output.
- Every command line of its ```sh blocks names what exists: a script run by `bash` or the
  venv's Python, a module run with `-m`, a console script of the venv (declared in
  cosim/pyproject.toml, its function defined), a workspace crate of `cargo -p`, an example of
  `--example`, and every repository file given as an argument (outputs under out/ and target/
  excepted).
- "The two commands" are two, and .ci/run runs the test one.
- Every relative link and image of the README, of docs/*.md and of the crates' READMEs
  resolves to a file, and a link's #anchor to a heading of the document it points to.
"""

import ast
import importlib.util
import re
import shlex
import subprocess
import sys
import tomllib

import pytest

from conftest import ROOT, packaged

README = ROOT / "README.md"
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```[ \t]*$", re.S | re.M)


def blocks(lang, text=None):
    """The fenced blocks of `lang` in the README (or `text`), in order."""
    text = README.read_text() if text is None else text
    return [body for kind, body in FENCE.findall(text) if kind == lang]


PYTHON = blocks("python")


def test_the_readme_has_python_snippets():
    assert len(PYTHON) >= 3, "the README's fmpy and co-simulation snippets are gone"


@pytest.mark.parametrize("index", range(len(PYTHON)), ids=lambda i: f"python-block-{i + 1}")
def test_python_snippet_runs(index, tmp_path):
    fmu_dir = ROOT / "target" / "fmu"
    for fmu in ("FlappingWing.fmu", "DcMotorDrive.fmu", "fmi3/FlappingWing.fmu",
                "fmi3/DcMotorDrive.fmu"):
        packaged(fmu_dir / fmu)
    (tmp_path / "target").mkdir()
    (tmp_path / "target" / "fmu").symlink_to(fmu_dir, target_is_directory=True)
    script = tmp_path / f"readme_block_{index + 1}.py"
    script.write_text(PYTHON[index])
    run = subprocess.run([sys.executable, script.name], cwd=tmp_path, capture_output=True,
                         text=True, timeout=600)
    assert run.returncode == 0, (
        f"README python block {index + 1} failed (exit {run.returncode}):\n"
        f"{PYTHON[index]}\n--- stdout\n{run.stdout}\n--- stderr\n{run.stderr}")


def command_lines(text):
    """Each command of the sh blocks as its words: continuation lines joined, comments and
    leading VAR=value assignments dropped."""
    out = []
    for body in blocks("sh", text):
        for line in body.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            while words and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=\S*", words[0]):
                words = words[1:]
            if words:
                out.append(words)
    return out


def workspace_packages():
    """The package names of the workspace's members."""
    members = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["members"]
    names = set()
    for member in members:
        manifest = tomllib.loads((ROOT / member / "Cargo.toml").read_text())
        names.add(manifest["package"]["name"])
    return names


def console_scripts():
    """The venv's console scripts this repository declares: name -> 'module:function'."""
    project = tomllib.loads((ROOT / "cosim" / "pyproject.toml").read_text())
    return project["project"]["scripts"]


def module_file(name):
    """The file of a module of this repository, or None."""
    base = ROOT.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py", base / "__main__.py"):
        if candidate.is_file():
            return candidate
    return None


def defines(path, function):
    tree = ast.parse(path.read_text())
    return any(isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name == function
               for node in tree.body)


def problems_of(words, packages, scripts):
    """What a command line names that does not exist."""
    found = []
    program, args = words[0], words[1:]

    def need_file(path, what):
        if not (ROOT / path).is_file():
            found.append(f"{what} {path} does not exist")

    if program == "bash":
        need_file(args[0], "script")
    elif program.endswith("/python") or program in ("python", "python3"):
        if args[:1] == ["-m"]:
            name = args[1]
            ours = (ROOT / name.split(".")[0]).is_dir()
            if module_file(name) is None if ours else importlib.util.find_spec(name) is None:
                found.append(f"module {name} does not exist")
        else:
            need_file(args[0], "script")
    elif program.startswith(".venv/bin/"):
        name = program.removeprefix(".venv/bin/")
        if name not in scripts:
            found.append(f"console script {name} is not declared in cosim/pyproject.toml")
        else:
            module, function = scripts[name].split(":")
            path = module_file(module)
            if path is None or not defines(path, function):
                found.append(f"console script {name}: {scripts[name]} is not defined")
    elif program == "cargo":
        for flag, value in zip(args, args[1:]):
            if flag in ("-p", "--package") and value not in packages:
                found.append(f"cargo package {value} is not in the workspace")
            if flag == "--example" and not (ROOT / "examples" / f"{value}.rs").is_file() \
                    and not any(ROOT.glob(f"*/examples/{value}.rs")):
                found.append(f"cargo example {value} does not exist")
    else:
        found.append(f"unknown program {program!r}: teach tests/test_readme.py to check it")
    for word in args:
        if ("/" in word and re.search(r"\.(py|sh|toml|rs|c|xml|csv|json|ssp|fmu)$", word)
                and not word.startswith(("out/", "target/", "/", "-"))
                and "=" not in word):
            need_file(word, "file")
    return found


def test_every_command_names_what_exists():
    packages, scripts = workspace_packages(), console_scripts()
    lines = command_lines(README.read_text())
    assert len(lines) >= 5
    bad = [f"{' '.join(w)}: {p}" for w in lines for p in problems_of(w, packages, scripts)]
    assert not bad, "README commands refer to what does not exist:\n" + "\n".join(bad)


def test_the_command_checker_can_fail():
    packages, scripts = workspace_packages(), console_scripts()
    for words in (["bash", "scripts/nothing.sh"], ["cargo", "run", "-p", "no-such-crate"],
                  [".venv/bin/python", "-m", "cosim.no_such_module"],
                  [".venv/bin/no-such-script"], ["make", "all"],
                  [".venv/bin/flapping-campaign", "cosim/examples/none.toml"]):
        assert problems_of(words, packages, scripts), words


def test_two_commands_and_ci_runs_the_test_one():
    text = README.read_text()
    section = text.split("## The two commands", 1)[1].split("\n## ", 1)[0]
    first = blocks("sh", section)[0]
    assert command_lines("```sh\n" + first + "```\n") == [["bash", "scripts/run.sh"],
                                                          ["bash", "scripts/test.sh"]]
    ci = (ROOT / ".ci" / "run").read_text()
    assert re.search(r"^bash scripts/test\.sh\s*$", ci, re.M), ".ci/run does not run the test command"


# Relative links.

LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def without_code(text):
    text = FENCE.sub("", text)
    return re.sub(r"`[^`\n]*`", "", text)


def anchors(path):
    """GitHub's anchors of a Markdown file's headings."""
    seen, out = {}, set()
    for line in FENCE.sub("", path.read_text()).splitlines():
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def documents():
    docs = [README, *sorted((ROOT / "docs").glob("*.md"))]
    docs += sorted(p for p in ROOT.glob("*/README.md") if p.parent.name not in ("target", ".venv"))
    return docs


def broken_links(path, root=ROOT):
    """The relative links and images of a Markdown file that do not resolve."""
    bad = []
    for target in LINK.findall(without_code(path.read_text())):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):
            continue  # http:, https:, mailto:
        file, _, anchor = target.partition("#")
        dest = (path.parent / file).resolve() if file else path
        if not dest.exists():
            bad.append(f"{path.relative_to(root)}: {target} (no {file})")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            bad.append(f"{path.relative_to(root)}: {target} (no heading #{anchor})")
    return bad


def test_every_relative_link_resolves():
    docs = documents()
    assert README in docs and ROOT / "docs" / "performance.md" in docs
    bad = [b for d in docs for b in broken_links(d)]
    assert not bad, "broken links:\n" + "\n".join(bad)


def test_the_link_checker_can_fail(tmp_path):
    doc = tmp_path / "x.md"
    doc.write_text("# Title\n\n[a](missing.md) [b](#title) [c](#nowhere) `[d](in-code.md)`\n")
    assert broken_links(doc, root=tmp_path) == [
        "x.md: missing.md (no missing.md)", "x.md: #nowhere (no heading #nowhere)"]


def test_anchors_as_github_makes_them():
    doc = ROOT / "docs" / "performance.md"
    found = anchors(doc)
    assert "over-the-flight-envelope" in found
    assert "system-speed-masters-and-campaigns-issue-20" in found
    assert "one-dostep-bash-scriptsbenchsh" in found
