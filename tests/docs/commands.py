#!/usr/bin/env python3
"""Runs every command block of the READMEs as written, so the docs cannot drift from the code.

The ```sh, ```bash, ```shell and ```console blocks are extracted from FILES (never copied into a
test) and run in a scratch folder that links to every top-level entry of the repository except
`out/` and `.venv/`, so the relative paths of the docs resolve while what a block writes
(`out/paper`, `campaign.toml`, `app`, a fresh `.venv`) lands in the scratch folder. The
environment is a clean one: HOME is a fresh folder (cargo and rustup keep their own homes), PATH
is the system's plus cargo's, the machine's network settings (proxies, CA bundles) are kept, and
`cargo` runs on the repository's workspace (`--manifest-path`), so a block's build is the
repository's own build, not a second one (a script that puts cargo's own bin folder first, as
wasm/build.sh does, builds the workspace crates once more from the scratch path; the registry
crates are shared). `python` is the test venv's interpreter (the Python with fmpy that
README.md's `pip install fmpy` asks for).

- sh/bash/shell blocks run as one `bash -e -o pipefail` script each; they pass when it exits 0.
- console blocks (and any block with `$ ` prompts): each `$ ` line is a command, the lines below
  it up to the next `$ ` its expected output (stdout and stderr together, exactly). One shell runs the whole block, so an
  `export` holds for the lines after it.
- A command line that names `http://127.0.0.1:PORT` in its comment starts a server: it passes
  when that URL answers 200 with a body; then the server's process group is stopped.

A `<!-- commands: ... -->` comment on the line before a block (blank lines allowed) says, `;`
separated:
- `not run (REASON)`: the block is not run; it is listed, and never counted as passed.
- `skip "LINE" (REASON)`: that line of the block is not run (listed as not run).
- `stdout: FILE`: the block's stdout must equal FILE, except the line "N runs in ... s" (time).
- `synopsis`: a usage block: every `--flag` of each `strato SUB` line must appear in
  `strato SUB --help` (the block is not run).
- `with app.c from FILE`: the first ```c block of FILE is written to `app.c` first.
Blocks that need root (`sudo`) are listed as not run when the test is not root.

Usage: commands.py [FILE...]   (default: FILES). Exit 1 when a block fails. STRATO_DOCS_SCRATCH=DIR
runs in DIR (a new folder) and keeps it.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FILES = ["README.md", "ffi/README.md", "fmu/README.md", "python/README.md", "wasm/README.md"]
LANGS = {"sh", "bash", "shell", "console"}
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```[ \t]*$", re.M | re.S)
MARKER = re.compile(r"^<!--\s*commands:\s*(.*?)\s*-->$")
URL = re.compile(r"#.*(http://127\.0\.0\.1:\d+/?)")
TIMING = re.compile(r"^\d+ runs in .*$", re.M)
TIMEOUT = 1800  # s per block: a fresh pip install or a cold build of the wasm tools

passed, failed, not_run = [], [], []


def blocks(path):
    """(line, lang, text, marker) of every command block of the file."""
    text = open(os.path.join(ROOT, path)).read()
    for m in FENCE.finditer(text):
        if m.group(1) not in LANGS:
            continue
        before = text[: m.start()].rstrip().rsplit("\n", 1)[-1]
        marker = MARKER.match(before.strip())
        yield text[: m.start()].count("\n") + 1, m.group(1), m.group(2), marker.group(1) if marker else ""


def options(marker):
    """The marker's options as (name, argument) pairs."""
    out = []
    for part in filter(None, (p.strip() for p in marker.split(";"))):
        m = re.match(r'(not run|skip|stdout:|synopsis|with app\.c from)\s*(.*)', part)
        if not m:
            raise SystemExit(f"unknown commands marker: {part!r}")
        out.append((m.group(1).rstrip(":"), m.group(2)))
    return out


def scratch_dir():
    d = os.environ.get("STRATO_DOCS_SCRATCH") or tempfile.mkdtemp(prefix="strato-docs-")
    os.makedirs(d)
    for name in os.listdir(ROOT):
        if name not in ("out", ".venv", ".git"):
            os.symlink(os.path.join(ROOT, name), os.path.join(d, name))
    os.makedirs(os.path.join(d, "home"))
    bin_dir = os.path.join(d, ".bin")
    os.makedirs(bin_dir)
    real_cargo = shutil.which("cargo")
    # Build-type subcommands act on the repository's workspace; others (install, ...) unchanged.
    with open(os.path.join(bin_dir, "cargo"), "w") as f:
        f.write(f"""#!/bin/sh
case "$1" in
  build|run|test|check|doc|clippy|bench) sub=$1; shift; exec "{real_cargo}" "$sub" --manifest-path "{ROOT}/Cargo.toml" "$@" ;;
esac
exec "{real_cargo}" "$@"
""")
    with open(os.path.join(bin_dir, "python"), "w") as f:
        f.write(f'#!/bin/sh\nexec "{ROOT}/.venv/bin/python" "$@"\n')
    for tool in ("cargo", "python"):
        os.chmod(os.path.join(bin_dir, tool), 0o755)
    return d


def environment(d):
    cargo_home = os.environ.get("CARGO_HOME", os.path.expanduser("~/.cargo"))
    rustup_home = os.environ.get("RUSTUP_HOME", os.path.expanduser("~/.rustup"))
    path = [os.path.join(d, ".bin"), os.path.join(cargo_home, "bin"),
            "/usr/local/sbin", "/usr/local/bin", "/usr/sbin", "/usr/bin", "/sbin", "/bin"]
    env = {"PATH": ":".join(path), "HOME": os.path.join(d, "home"), "CARGO_HOME": cargo_home,
           "RUSTUP_HOME": rustup_home, "LANG": "C.UTF-8", "TERM": "dumb", "CARGO_TERM_COLOR": "never"}
    # The machine's network settings (proxies, CA bundles, package mirrors), which any user of
    # this machine has too; nothing else of the calling environment.
    network = re.compile(r"(?i)^(https?_proxy|no_proxy|all_proxy|ssl_cert_(file|dir)|requests_ca_bundle|"
                         r"curl_ca_bundle|node_extra_ca_certs|pip_.*|cargo_http_.*|cargo_net_.*|uv_.*)$")
    env.update({k: v for k, v in os.environ.items() if network.match(k)})
    return env


def c_example(path):
    text = open(os.path.join(ROOT, path)).read()
    return re.search(r"^```c\n(.*?)^```", text, re.M | re.S).group(1)


def run_server(cmd, url, d, env):
    proc = subprocess.Popen(["bash", "-c", cmd], cwd=d, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.time() + TIMEOUT
    try:
        while time.time() < deadline and proc.poll() is None:
            try:
                with urllib.request.urlopen(url, timeout=5) as r:
                    body = r.read()
                    return (r.status == 200 and len(body) > 0), f"{url}: {r.status}, {len(body)} bytes"
            except OSError:
                time.sleep(1)
        return False, f"{url} never answered (exit {proc.poll()})"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, 15)
        out = proc.communicate(timeout=60)[0]
        if out and os.environ.get("STRATO_DOCS_VERBOSE"):
            print(out)


def run_script(lines, d, env):
    """Runs the lines as bash -e -o pipefail scripts, servers (see above) on their own:
    (ok, stdout, stderr)."""
    script, out, err = [], "", ""
    for line in lines + [None]:
        m = URL.search(line) if line else None
        if line is not None and not m:
            script.append(line)
            continue
        if script:
            r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", "\n".join(script)], cwd=d, env=env,
                               capture_output=True, text=True, timeout=TIMEOUT)
            out, err, script = out + r.stdout, err + r.stderr, []
            if r.returncode != 0:
                return False, out, err + f"(exit {r.returncode})"
        if m:
            ok, why = run_server(line, m.group(1), d, env)
            out += why + "\n"
            if not ok:
                return False, out, err
    return True, out, err


def run_console(text, d, env):
    """The $ commands of a console block in one shell; each command's output against the block's."""
    cmds, expected = [], []
    for line in text.splitlines():
        if line.startswith("$ "):
            cmds.append(line[2:])
            expected.append([])
        elif cmds:
            expected[-1].append(line)
    script = "".join(f"echo '@@strato-cmd {k}'\n{c} 2>&1\n" for k, c in enumerate(cmds))
    r = subprocess.run(["bash", "-c", script], cwd=d, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    got = re.split(r"^@@strato-cmd \d+\n", r.stdout, flags=re.M)[1:]
    problems = []
    for k, cmd in enumerate(cmds):
        out = got[k].rstrip("\n").split("\n") if k < len(got) and got[k] else []
        want = [w for w in expected[k]]
        while want and not want[-1].strip():
            want.pop()
        if out != want:
            problems.append(f"$ {cmd}\n  expected: {want}\n  got:      {out}")
    if r.stderr:
        problems.append("stderr: " + r.stderr)
    return not problems, "\n".join(problems)


def synopsis(text):
    """Every --flag of each `strato SUB` line is in `strato SUB --help`."""
    strato = os.path.join(ROOT, "target", "release", "strato")
    problems, commands = [], []
    for line in text.splitlines():
        line = line.split("#")[0]
        if line.startswith("strato "):
            commands.append(line)
        elif line.startswith(" ") and commands:
            commands[-1] += line
    helps = {}
    for c in commands:
        sub = c.split()[1]
        if sub not in helps:
            r = subprocess.run([strato, sub, "--help"], capture_output=True, text=True)
            helps[sub] = r.stdout if r.returncode == 0 else None
        if helps[sub] is None:
            problems.append(f"strato {sub}: no such command")
            continue
        for flag in re.findall(r"--[a-z][a-z-]*", c):
            if not re.search(re.escape(flag) + r"\b", helps[sub]):
                problems.append(f"strato {sub}: {flag} is not in its --help")
    return not problems and bool(commands), "\n".join(problems) or f"{len(commands)} commands"


def check(path, line, lang, text, marker, d, env):
    where = f"{path}:{line}"
    first = text.strip().splitlines()[0] if text.strip() else ""
    opts = options(marker)
    names = [o for o, _ in opts]
    for o, arg in opts:
        if o == "not run":
            not_run.append(f"{where} `{first}`: {arg}")
            return
    if "synopsis" in names:
        ok, why = synopsis(text)
        (passed if ok else failed).append(f"{where} synopsis ({why})")
        print(f"[docs] ok: {where} synopsis ({why})" if ok else f"[docs] FAILED: {where} synopsis:\n{why}")
        return
    if "sudo " in text and os.geteuid() != 0:
        not_run.append(f"{where} `{first}`: needs root (sudo), and this test is not root")
        return
    for o, arg in opts:
        if o == "with app.c from":
            with open(os.path.join(d, "app.c"), "w") as f:
                f.write(c_example(arg))
    skipped = [arg for o, arg in opts if o == "skip"]
    started = time.time()
    # A block that shows `$ ` prompts is a console session, whatever its fence says.
    if lang == "console" or any(x.startswith("$ ") for x in text.splitlines()):
        ok, why = run_console(text, d, env)
    else:
        lines = text.splitlines()
        for s in skipped:
            m = re.match(r'"([^"]*)"\s*(.*)', s)
            if not m or m.group(1) not in lines:
                failed.append(f"{where}: skip {s!r} names no line of the block")
                return
            lines = [x for x in lines if x != m.group(1)]
            not_run.append(f"{where} `{m.group(1)}`: {m.group(2).strip('()')}")
        ok, out, err = run_script(lines, d, env)
        why = out + err
        for o, arg in opts:
            if o == "stdout" and ok:
                want = open(os.path.join(ROOT, arg)).read()
                ok = TIMING.sub("", out).strip() == want.strip()
                why = f"stdout differs from {arg}:\n{out}" if not ok else why
    label = f"{where} `{first}`" + ("" if len(text.strip().splitlines()) == 1 else " ...")
    seconds = time.time() - started
    if ok:
        passed.append(label)
        print(f"[docs] ok ({seconds:.0f} s): {label}")
    else:
        failed.append(label)
        print(f"[docs] FAILED ({seconds:.0f} s): {label}\n{why[-4000:]}")


def main():
    sys.stdout.reconfigure(line_buffering=True)
    files = sys.argv[1:] or FILES
    d = scratch_dir()
    env = environment(d)
    print(f"[docs] command blocks of {', '.join(files)}, run in {d}")
    try:
        for path in files:
            for line, lang, text, marker in blocks(path):
                check(path, line, lang, text, marker, d, env)
    finally:
        if not os.environ.get("STRATO_DOCS_SCRATCH"):
            shutil.rmtree(d, ignore_errors=True)
    for n in not_run:
        print(f"[docs] not run: {n}")
    print(f"[docs] command blocks: {len(passed)} passed, {len(failed)} failed, {len(not_run)} not run (listed above)")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
