"""The pages against the code of today.

Every shell command quoted in a code block of README.md and docs/*.md (and
every inline driver command) is checked to parse with today's driver and
decks, without running anything long:

* driver commands (``python3 -m lubcontact...``, ``lubcontact-reversal``):
  each ``--flag`` appears in the ``--help`` of the (sub)command, run as a
  subprocess, a value of a flag with choices is one of them, and every
  ``--override VAR`` is a deck variable or a setting the help names;
* LAMMPS commands (``lmp_lubcontact``, ``lmp``): the ``-in`` deck exists in
  the folder the block is in, every ``-var NAME`` is a ``variable NAME
  index`` of that deck or a file it includes, and every other switch is
  one of LAMMPS's;
* ``./lubcontact`` and ``bench/run``: the subcommand is one their usage
  names; other repository scripts and every repository path quoted in
  backticks exist.

Only subprocesses and files are used, no imports of the driver, so the test
holds whatever the driver's modules are called inside.  It also builds the
Sphinx documentation of every page with warnings as errors, and checks a
few facts that pages repeat from the code.
"""

import functools
import glob
import os
import re
import shlex
import subprocess
import sys

import pytest

from conftest import REPO

PAGES = ["README.md"] + sorted(os.path.relpath(p, REPO)
                               for p in glob.glob(os.path.join(REPO, "docs", "*.md")))
PYTHONS = {"python", "python3", "/usr/bin/python3", "python3.11"}
LAMMPS_EXES = {"lmp_lubcontact", "lmp"}
# the command-line switches of LAMMPS (lmp -h), with the number of values each takes
LAMMPS_SWITCHES = {"-in": 1, "-i": 1, "-var": None, "-v": None, "-log": 1, "-l": 1,
                   "-screen": 1, "-sc": 1, "-echo": 1, "-e": 1, "-nocite": 0, "-nc": 0,
                   "-partition": None, "-p": None, "-plog": 1, "-pscreen": 1, "-sf": 1,
                   "-suffix": 1, "-pk": None, "-package": None, "-h": 0, "-help": 0,
                   "-nonbuf": 0, "-nb": 0, "-restart2data": None, "-restart2dump": None,
                   "-reorder": None, "-mdi": 1, "-k": None, "-kokkos": None}
# generated, machine-local or user folders: quoted, but not in the repository
NOT_IN_REPO = ("build", "build-2025", "results")
SEPARATORS = {"|", "||", "&&", ";", "&"}
REDIRECTS = {">", ">>", "<", "2>", "&>"}


# ---------------------------------------------------------------------------
# extraction


def code_blocks(text):
    """[(language, first line number, body)] of the fenced blocks of a Markdown page."""
    blocks = []
    for m in re.finditer(r"^```([\w-]*)[^\n]*\n(.*?)^```", text, flags=re.S | re.M):
        blocks.append((m.group(1), text.count("\n", 0, m.start()) + 2, m.group(2)))
    return blocks


def inline_commands(text):
    """Inline code spans outside the fenced blocks that call the driver."""
    prose = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    spans = re.findall(r"`([^`\n]+)`", re.sub(r"\n", " ", prose))
    return [s for s in spans if re.search(r"-m lubcontact\b", s) and "..." not in s]


def shell_lines(body):
    """The logical lines of a shell block, continuations joined."""
    lines, current = [], ""
    for raw in body.split("\n"):
        if raw.rstrip().endswith("\\"):
            current += raw.rstrip()[:-1] + " "
            continue
        lines.append(current + raw)
        current = ""
    if current:
        lines.append(current)
    return [line for line in lines if line.strip()]


def tokens_of(line, variables):
    """Shell words of a line, $NAME expanded from the block's assignments."""
    def expand(m):
        name = m.group(1) or m.group(2)
        return variables.get(name, m.group(0))
    line = re.sub(r"\$\{(\w+)\}|\$(\w+)", expand, line)
    lexer = shlex.shlex(line, posix=True, punctuation_chars=True)
    lexer.whitespace_split = True
    return list(lexer)


def commands_of(tokens):
    """Split a line's words into commands at | && ; and drop redirections;
    returns [(words, files the command writes)]."""
    commands, words, writes = [], [], []
    it = iter(tokens)
    for word in it:
        if word in SEPARATORS:
            commands.append((words, writes))
            words, writes = [], []
        elif word in REDIRECTS:
            target = next(it, "")
            if word != "<":
                writes.append(target)
        else:
            words.append(word)
    commands.append((words, writes))
    return [(w, f) for w, f in commands if w]


# ---------------------------------------------------------------------------
# what today's code accepts


@functools.lru_cache(maxsize=None)
def help_text(module, subcommand=()):
    env = dict(os.environ, PYTHONPATH=os.path.join(REPO, "python"))
    proc = subprocess.run([sys.executable, "-m", module, *subcommand, "--help"], cwd=REPO,
                          env=env, capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stdout + proc.stderr


@functools.lru_cache(maxsize=None)
def usage_of(script):
    """What a repository script without arguments prints: its usage."""
    proc = subprocess.run([script], cwd=REPO, capture_output=True, text=True, timeout=60)
    return proc.stdout + proc.stderr


@functools.lru_cache(maxsize=None)
def deck_variables(deck):
    """Names of the index variables of a deck and of every file it can include
    (its folder's decks and the files its include lines name)."""
    folder = os.path.dirname(deck)
    files = {deck} | set(glob.glob(os.path.join(folder, "*.lmp")))
    names = set()
    seen = set()
    while files:
        path = files.pop()
        if path in seen or not os.path.isfile(path):
            continue
        seen.add(path)
        with open(path) as f:
            text = f.read()
        names |= set(re.findall(r"^\s*variable\s+(\w+)\s+index\b", text, flags=re.M))
        for inc in re.findall(r"include\s+([^\s\"'&]+)", text):
            if "$" not in inc:
                files.add(os.path.normpath(os.path.join(os.path.dirname(path), inc)))
    return frozenset(names)


def mentions(text, flag):
    return re.search(r"(?<![\w-])" + re.escape(flag) + r"(?![\w-])", text) is not None


def choices_of(text, flag):
    m = re.search(re.escape(flag) + r" \{([^}]*)\}", text)
    return set(m.group(1).split(",")) if m else None


# ---------------------------------------------------------------------------
# the checks; each returns a list of problems


def check_driver(module, args, where):
    problems = []
    subcommand = []
    for word in args:        # leading words that are subcommands of the module
        if word.startswith("-"):
            break
        subcommand.append(word)
    while subcommand and help_text(module, tuple(subcommand))[0] != 0:
        subcommand.pop()
    rc, text = help_text(module, tuple(subcommand))
    name = " ".join([module] + subcommand)
    if rc != 0:
        return [f"{where}: python3 -m {name} --help fails: {text[-300:]}"]
    decks = deck_variables(os.path.join(REPO, "examples", "reversal", "in.reversal"))
    rest = args[len(subcommand):]
    for k, word in enumerate(rest):
        if not word.startswith("-") or word in ("-", "--"):
            continue
        flag = word.split("=", 1)[0]
        if not mentions(text, flag):
            problems.append(f"{where}: {name} has no option {flag}")
            continue
        choices = choices_of(text, flag)
        value = word.split("=", 1)[1] if "=" in word else (rest[k + 1] if k + 1 < len(rest) else "")
        if choices is not None:
            for v in value.split("|"):
                if v not in choices:
                    problems.append(f"{where}: {name} {flag} takes {sorted(choices)}, not {v}")
        if flag == "--override":
            if not (value in decks or mentions(text, value)):
                problems.append(f"{where}: --override {value}: neither a variable of "
                                f"examples/reversal's decks nor a setting {name} names")
    return problems


def check_lammps(exe, args, cwd, created, where):
    problems = []
    if "/" in exe:
        path = os.path.normpath(os.path.join(cwd, exe))
        rel = os.path.relpath(path, REPO)
        if rel.split(os.sep)[0] in NOT_IN_REPO:
            if rel not in ("build/lmp_lubcontact", "build-2025/lmp_lubcontact"):
                problems.append(f"{where}: {exe} from {os.path.relpath(cwd, REPO)} is {rel}, "
                                "not the build's build/lmp_lubcontact")
        elif not rel.startswith("..") and not os.path.exists(path):
            problems.append(f"{where}: {exe} does not exist")
    deck, given = None, []
    k = 0
    while k < len(args):
        word = args[k]
        if word not in LAMMPS_SWITCHES:
            problems.append(f"{where}: {word} is no LAMMPS command-line switch")
            k += 1
            continue
        if word in ("-in", "-i"):
            deck = args[k + 1] if k + 1 < len(args) else ""
        if word in ("-var", "-v"):
            given.append(args[k + 1] if k + 1 < len(args) else "")
        count = LAMMPS_SWITCHES[word]
        k += 1
        if count is None:       # values up to the next switch
            while k < len(args) and not args[k].startswith("-"):
                k += 1
        else:
            k += count
    if deck is None:
        return problems
    if deck in created:
        return problems          # written by the block itself
    path = os.path.normpath(os.path.join(cwd, deck))
    if not os.path.isfile(path):
        problems.append(f"{where}: deck {deck} not found in {os.path.relpath(cwd, REPO)}/")
        return problems
    names = deck_variables(path)
    for name in given:
        if name not in names:
            problems.append(f"{where}: {deck} defines no index variable {name}")
    return problems


def check_script(path_word, args, cwd, where):
    path = os.path.normpath(os.path.join(cwd, os.path.expanduser(path_word)))
    rel = os.path.relpath(path, REPO)
    if rel.startswith("..") or rel.split(os.sep)[0] in NOT_IN_REPO:
        return []
    if not os.path.exists(path):
        return [f"{where}: {path_word} does not exist (from {os.path.relpath(cwd, REPO)}/)"]
    if rel in ("lubcontact", os.path.join("bench", "run")):
        usage = usage_of(path)
        for word in args:
            for w in word.split("|"):
                if w.strip("[]") and not mentions(usage, w.strip("[]")):
                    return [f"{where}: {rel} {w}: not in its usage"]
    return []


def check_command(words, cwd, created, where):
    """Problems of one command; returns (problems, new cwd)."""
    env = {}
    while words and re.match(r"^\w+=", words[0]):
        key, value = words[0].split("=", 1)
        env[key] = value
        words = words[1:]
    if not words:
        return [], cwd
    if words[0] in ("mpirun", "mpiexec", "srun"):
        k = 1
        while k < len(words) and words[k].startswith("-"):
            k += 2 if words[k] in ("-np", "-n", "--np", "-N") else 1
        words = words[k:]
        if not words:
            return [], cwd
    exe, args = words[0], words[1:]
    base = os.path.basename(exe)
    if exe == "cd":
        target = os.path.normpath(os.path.join(cwd, os.path.expanduser(args[0] if args else "~")))
        if os.path.relpath(target, REPO).startswith("..") or not os.path.isdir(target):
            if os.path.relpath(target, REPO).startswith(".."):
                return [], None          # a folder of the user's: nothing more to check
            return [f"{where}: cd {args[0]}: no such folder"], cwd
        return [], target
    if exe in PYTHONS:
        if len(args) >= 2 and args[0] == "-m":
            if args[1].startswith("lubcontact"):
                return check_driver(args[1], args[2:], where), cwd
            return [], cwd
        if args and args[0].endswith(".py"):
            return check_script(args[0], [], cwd, where), cwd
        return [], cwd
    if base == "lubcontact-reversal":
        return check_driver("lubcontact.reversal", args, where), cwd
    if base in LAMMPS_EXES:
        return check_lammps(exe, args, cwd, created, where), cwd
    if "/" in exe:
        return check_script(exe, args, cwd, where), cwd
    return [], cwd


def check_shell(body, where, start_cwd=REPO):
    problems = []
    cwd = start_cwd
    variables = {"HOME": os.path.expanduser("~"), "PWD": REPO}
    created = set()
    for line in shell_lines(body):
        if cwd is None:
            break
        try:
            tokens = tokens_of(line, variables)
        except ValueError as e:
            problems.append(f"{where}: cannot split {line!r}: {e}")
            continue
        for words, writes in commands_of(tokens):
            if all(re.match(r"^\w+=", w) for w in words):     # NAME=value: remember it
                for w in words:
                    key, value = w.split("=", 1)
                    variables[key] = value
                continue
            variables["PWD"] = cwd
            found, cwd = check_command(words, cwd, created, where)
            problems += found
            created |= set(writes)
            if cwd is None:
                break
    return problems


def check_paths(text, where):
    """Repository paths quoted in backticks exist."""
    problems = []
    top = {e for e in os.listdir(REPO)
           if not e.startswith(".") and os.path.isdir(os.path.join(REPO, e))} - set(NOT_IN_REPO)
    prose = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    for span in set(re.findall(r"`([^`\s]+)`", prose)):
        path = span.rstrip(".,:;)")
        if "/" not in path or not re.match(r"^[\w.*/-]+$", path):
            continue
        if path.split("/")[0] not in top:
            continue
        if not glob.glob(os.path.join(REPO, path)):
            problems.append(f"{where}: `{span}` does not exist in the repository")
    return problems


def check_page(text, page):
    problems = []
    start = REPO
    for lang, line, body in code_blocks(text):
        if lang in ("sh", "bash", "shell", "console"):
            problems += check_shell(body, f"{page}:{line}", start)
    for k, command in enumerate(inline_commands(text)):
        problems += check_shell(command, f"{page}: inline `{command[:50]}`")
    problems += check_paths(text, page)
    return problems


# ---------------------------------------------------------------------------
# the tests


@pytest.mark.parametrize("page", PAGES)
def test_every_quoted_command_parses_with_todays_driver_and_decks(page):
    with open(os.path.join(REPO, page)) as f:
        text = f.read()
    problems = check_page(text, page)
    assert not problems, "\n".join(problems)


BROKEN = [
    ("a driver flag it does not have",
     "```sh\nPYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal --scale quick --bogus 1\n```\n"),
    ("a choice it does not offer",
     "```sh\nPYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal --figure 9z\n```\n"),
    ("an override no deck knows",
     "```sh\nPYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal --override no_such_var 1\n```\n"),
    ("a deck variable the deck lacks",
     "```sh\ncd examples/reversal\n../../build/lmp_lubcontact -in in.reversal -var no_such_var 1\n```\n"),
    ("a deck run from the wrong folder",
     "```sh\nbuild/lmp_lubcontact -in in.shear\n```\n"),
    ("a subcommand ./lubcontact lacks", "```sh\n./lubcontact reproduce huge\n```\n"),
    ("a path that is gone", "See `examples/nowhere/in.nothing`.\n"),
]


@pytest.mark.parametrize("what,page", BROKEN, ids=[b[0] for b in BROKEN])
def test_the_check_fails_on_a_broken_page(what, page):
    assert check_page(page, "scratch.md"), what


def test_sphinx_builds_every_page_without_warnings(tmp_path):
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_parser")
    proc = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                           "html", os.path.join(REPO, "docs"), str(tmp_path / "html")],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    pages = [os.path.splitext(os.path.basename(p))[0]
             for p in glob.glob(os.path.join(REPO, "docs", "*.rst"))
             + glob.glob(os.path.join(REPO, "docs", "*.md"))]
    missing = [p for p in pages if not (tmp_path / "html" / f"{p}.html").exists()]
    assert not missing, f"pages outside the build: {missing}"


def read(*parts):
    with open(os.path.join(REPO, *parts)) as f:
        return f.read()


def test_readme_lists_the_packages_set_up_installs():
    script = read("lubcontact")
    listed = re.search(r"^packages=\((.*?)\)", script, flags=re.S | re.M).group(1)
    packages = re.findall(r"[\w.+-]+", re.sub(r"#[^\n]*", "", listed))
    readme = read("README.md")
    missing = [p for p in packages if not mentions(readme, p)]
    assert not missing, f"README's set-up list omits {missing}"


def test_pages_quote_the_accuracy_warning_of_the_code():
    fraction = re.search(r"ACCURATE_FRACTION = ([\d.]+)",
                         read("src", "USER-LUBCONTACT", "pair_lubcontact.cpp")).group(1)
    page = read("docs", "pair_lubcontact.rst")
    assert f"exceeds {fraction} of it" in page
    assert f"above {fraction} of the estimate" in page
    assert "or half of it" not in page


def test_plugin_list_names_every_style():
    header = read("src", "USER-LUBCONTACT", "lubcontact_styles.h")
    styles = []
    for kind, body in re.findall(r"define LUBCONTACT_(PAIR|FIX|COMPUTE)_STYLES\(X\)(.*?)\n(?!\s)",
                                 header, flags=re.S):
        styles += [(kind, name) for name in re.findall(r"X\(([^,\s]+),", body)]
    assert len(styles) >= 4, styles
    install = " ".join(read("docs", "install.md").split())
    for kind, name in styles:
        assert f"{kind.lower()} style plugin {name}" in install, (kind, name)


def test_performance_tables_are_what_bench_report_writes(tmp_path):
    """The tables of docs/performance.md are regenerated from bench/results by
    bench/report.py (run on a copy, so the page itself is left alone)."""
    pytest.importorskip("matplotlib")
    import shutil
    for d in ("bench", "docs"):
        shutil.copytree(os.path.join(REPO, d), tmp_path / d)
    proc = subprocess.run([sys.executable, str(tmp_path / "bench" / "report.py")],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, MPLBACKEND="Agg"))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (tmp_path / "docs" / "performance.md").read_text() == read("docs", "performance.md")
