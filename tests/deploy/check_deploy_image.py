#!/usr/bin/env python3
"""Checks what deploy/Dockerfile puts in the image, without a container engine, and runs the
image's entrypoint (deploy/evo-entrypoint.sh) for real.

The Dockerfile: a build stage from debian:12 whose packages are scripts/setup.sh's, installing
the build's runtime component; a runtime stage from debian:12 that installs no compiler, build
tool or -dev package (neither named nor pulled in by a dependency, going by this machine's
dpkg database), copies nothing from the build context but the DDS configurations and the
entrypoint (so no job file and no sources), takes only the runtime component's install prefix
from the build stage, and runs as a numeric non-root USER created in that stage. The runtime
component is installed from this build folder exactly as the build stage does (cmake --install
--component runtime): it holds bin/evo, the three SDK libraries and share/evo, and no headers,
CMake package, plugin sources or job file; every shared library `ldd` lists for that evo
resolves inside the prefix or to a file of a package the runtime stage installs (or one of their
dependencies), the packages of the libraries it links by name are named in the stage, and that
evo runs a job. The root .dockerignore leaves out build folders, runs and .git, and no file
the repository tracks.

The entrypoint, around that installed evo: EVO_ON_BAD_INPUT=exit passes every exit code on;
=hold passes 0 and 1 on, forwards SIGTERM (a running job checkpoints and exits 1), and on exit 2
stays up, logs the reason, writes the held file (which the image's HEALTHCHECK then fails on),
and exits 2 when stopped, leaving no process behind; a stale held file is removed at start.

Usage: check_deploy_image.py EVO_BINARY SOURCE_DIR BUILD_DIR SCRATCH_DIR
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dds_domain  # noqa: E402 - this folder's helpers
import dockerfile  # noqa: E402

FAILURES = []

# Packages a runtime image must not hold: compilers, linkers, build tools, headers.
TOOLCHAIN = re.compile(r"^(gcc|g\+\+|cpp|clang|llvm|lld|binutils|make|cmake|ninja-build|"
                       r"build-essential|dpkg-dev|protobuf-compiler|cyclonedds-tools|pkg-config|pkgconf)"
                       r"([-.\d]*|-x86-64-linux-gnu|-common)$|-dev$")


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print(f"check_deploy_image: FAIL: {what}", flush=True)
    return condition


# --------------------------------------------------------------------------------------------
def package_of(path):
    """The Debian package that owns a library file (dpkg knows /lib or /usr/lib, per package)."""
    candidates = [path, os.path.realpath(path)]
    for p in list(candidates):
        if p.startswith("/lib") and not p.startswith("/lib/modules"):
            candidates.append("/usr" + p)
        elif p.startswith("/usr/lib"):
            candidates.append(p[len("/usr"):])
    for p in candidates:
        out = subprocess.run(["dpkg", "-S", p], capture_output=True, text=True)
        if out.returncode == 0:
            return out.stdout.split(":")[0].strip()
    return None


def installed(package):
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Status}", package], capture_output=True, text=True)
    return out.returncode == 0 and "install ok installed" in out.stdout


def dependency_closure(packages):
    """The packages and everything they depend on (Depends, Pre-Depends), as installed here; of
    alternatives (a | b) the first installed one."""
    seen, pending = set(), list(packages)
    while pending:
        package = pending.pop()
        if package in seen:
            continue
        seen.add(package)
        out = subprocess.run(["dpkg-query", "-W", "-f", "${Depends}, ${Pre-Depends}", package],
                             capture_output=True, text=True)
        for group in out.stdout.split(","):
            alternatives = [re.sub(r"\(.*?\)|:any", "", a).strip() for a in group.split("|")]
            alternatives = [a for a in alternatives if a]
            chosen = next((a for a in alternatives if installed(a)), alternatives[0] if alternatives else None)
            if chosen:
                pending.append(chosen)
    return seen


def ldd(binary, env=None):
    """(soname, resolved path or None) for every library the loader maps for binary."""
    out = subprocess.run(["ldd", binary], capture_output=True, text=True, env=env)
    libraries = []
    for line in out.stdout.splitlines():
        line = line.strip()
        if line.startswith("linux-vdso") or not line:
            continue
        if "=>" in line:
            name, target = [s.strip() for s in line.split("=>", 1)]
            path = target.split(" (")[0].strip()
            libraries.append((name, None if path == "not found" else path))
        else:
            libraries.append((os.path.basename(line.split(" (")[0]), line.split(" (")[0]))
    return libraries


def needed(binary):
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True)
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out.stdout)


def runpath(binary):
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True)
    match = re.search(r"\((?:RUNPATH|RPATH)\)\s+Library r(?:un)?path: \[([^\]]*)\]", out.stdout)
    return match.group(1) if match else None


# --------------------------------------------------------------------------------------------
def check_dockerfile(source):
    stages = dockerfile.parse(os.path.join(source, "deploy/Dockerfile"))
    if not check(len(stages) >= 2, "Dockerfile: a build stage and a runtime stage"):
        return None
    build, runtime = stages[0], stages[-1]
    check(build.base == "debian:12" and build.name == "build", "Dockerfile: the build stage is `FROM debian:12 AS build`")
    check(runtime.base == "debian:12", "Dockerfile: the runtime stage is FROM debian:12")

    # The build stage installs what scripts/setup.sh installs (a subset: no test tools).
    setup = open(os.path.join(source, "scripts/setup.sh")).read()
    setup_packages = set(re.search(r"PACKAGES=\((.*?)\)", setup, re.S).group(1).split())
    build_packages = dockerfile.apt_installed(build)
    check(build_packages and set(build_packages) <= setup_packages,
          f"Dockerfile: the build stage's packages are scripts/setup.sh's "
          f"(not there: {sorted(set(build_packages) - setup_packages)})")
    install = re.search(r"cmake --install (\S+) --prefix (\S+) (.*?)(?:$|&&|\n)", build.run_text())
    if not check(install is not None and "--component runtime" in install.group(3),
                 "Dockerfile: the build stage installs the runtime component (cmake --install ... --component runtime)"):
        return None
    prefix = install.group(2)

    # The runtime stage: its packages, what it copies, its user.
    packages = dockerfile.apt_installed(runtime)
    variables = [p for p in packages if p.startswith("$")]
    packages = [p for p in packages if not p.startswith("$")]
    for variable in variables:
        name = variable.strip("${}")
        check(runtime.arg_default(name) == "", f"Dockerfile: {variable} adds no package unless given (ARG {name}=\"\")")
    bad = [p for p in packages if TOOLCHAIN.search(p)]
    check(packages and not bad, f"Dockerfile: the runtime stage installs no compiler, build tool or -dev package ({bad})")
    missing = [p for p in packages if not installed(p)]
    check(not missing, f"Dockerfile: the runtime packages exist in Debian 12 (installed here: not {missing})")
    closure = dependency_closure(packages)
    pulled = sorted(p for p in closure if TOOLCHAIN.search(p))
    check(not pulled, f"Dockerfile: the runtime packages pull in no toolchain package ({pulled})")

    copies = dockerfile.copies(runtime)
    from_build = [(sources, dest) for stage, sources, dest in copies if stage == "build"]
    check(from_build == [([prefix + "/"], "/usr/local/")] or from_build == [([prefix], "/usr/local")],
          f"Dockerfile: the runtime stage takes only {prefix} (the runtime component) from the build stage: {from_build}")
    context_files = [s for stage, sources, _ in copies if stage is None for s in sources]
    check(set(context_files) <= {"deploy/cyclonedds-cluster.xml", "deploy/cyclonedds-loopback.xml",
                                 "deploy/evo-entrypoint.sh"},
          f"Dockerfile: the runtime stage copies only the DDS configurations and the entrypoint: {context_files}")
    for s in context_files:
        check(os.path.isfile(os.path.join(source, s)), f"Dockerfile: {s} exists")
    check(not any(s.endswith((".textproto", ".set", ".json")) or "examples" in s for s in context_files),
          "Dockerfile: no job file is copied into the image")
    check(("deploy/evo-entrypoint.sh", "/usr/local/bin/evo-entrypoint") in
          [(s, dest) for stage, sources, dest in copies if stage is None for s in sources],
          "Dockerfile: the entrypoint is installed as /usr/local/bin/evo-entrypoint")
    check(os.access(os.path.join(source, "deploy/evo-entrypoint.sh"), os.X_OK),
          "Dockerfile: deploy/evo-entrypoint.sh is executable (COPY keeps the mode)")
    check(dockerfile.exec_form(runtime.last("ENTRYPOINT", "[]")) == ["evo-entrypoint"],
          "Dockerfile: ENTRYPOINT [\"evo-entrypoint\"]")

    user = runtime.last("USER", "root")
    uid = user.split(":")[0]
    check(uid.isdigit() and int(uid) != 0,
          f"Dockerfile: the image runs as a numeric non-root USER (Kubernetes' runAsNonRoot can verify it): {user}")
    useradd = re.search(r"useradd [^&]*--uid (\d+)[^&]* (\w+)\s*(?:&&|$)", runtime.run_text())
    check(useradd is not None and useradd.group(1) == uid, f"Dockerfile: user {uid} is created in the runtime stage")
    workdir = runtime.last("WORKDIR", "/")
    volumes = [v for args in runtime.all("VOLUME") for v in dockerfile.exec_form(args)]
    check(volumes == [workdir.rstrip("/") + "/runs"],
          f"Dockerfile: the volume is <WORKDIR>/runs, where the default run folders are: {volumes}")
    check(re.search(r"install -d -o (\w+) -g \w+ [^&]*" + re.escape(workdir.rstrip("/") + "/runs"),
                    runtime.run_text()) is not None,
          "Dockerfile: the runs folder belongs to the image's user (a new volume copies that)")
    return {"prefix": prefix, "install": install.group(3).split(), "packages": packages, "closure": closure,
            "healthcheck": runtime.last("HEALTHCHECK", "")}


def check_runtime_component(source, build, scratch, image):
    """Installs the build folder's runtime component as the build stage does and looks at it."""
    prefix = os.path.join(scratch, "image")
    out = subprocess.run(["cmake", "--install", build, "--prefix", prefix] + image["install"],
                         capture_output=True, text=True)
    if not check(out.returncode == 0, f"cmake --install --component runtime: {out.stderr[-2000:]}"):
        return
    files = sorted(os.path.relpath(os.path.join(d, f), prefix) for d, _, fs in os.walk(prefix) for f in fs)
    for needed_file in ["bin/evo", "lib/libevo_proto.so", "lib/libevo_algorithms.so", "lib/libevo_sim.so",
                        "share/evo/python/evo_evaluator.py"]:
        check(needed_file in files, f"runtime component: {needed_file}")
    # The data files problems look up keep their place under each paper's folder.
    data = [os.path.join(paper, kind) for paper in sorted(os.listdir(os.path.join(source, "examples")))
            for kind in ("arenas", "models", "signals")
            if os.path.isdir(os.path.join(source, "examples", paper, kind))]
    check(len(data) >= 4, f"examples/: the papers' data folders: {data}")
    for folder in data:
        check(any(f.startswith(f"share/evo/{folder}/") for f in files), f"runtime component: share/evo/{folder}")
    sdk = [f for f in files if f.startswith(("include/", "lib/cmake/", "share/evo/examples/"))]
    check(not sdk, f"runtime component: no SDK piece (headers, CMake package, plugin sources): {sdk[:5]}")
    jobs = [f for f in files if f.endswith((".textproto", ".set"))]
    check(not jobs, f"runtime component: no job file: {jobs[:5]}")

    installed_evo = os.path.join(prefix, "bin/evo")
    check(runpath(installed_evo) == "$ORIGIN/../lib", f"installed evo: RUNPATH $ORIGIN/../lib ({runpath(installed_evo)})")
    # /usr/local/bin/evo in the image: its own libraries in /usr/local/lib, the rest packaged.
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    libraries = ldd(installed_evo, env)
    check(len(libraries) > 5, f"ldd {installed_evo}: {libraries}")
    for name, path in libraries:
        if not check(path is not None, f"ldd: {name} is found"):
            continue
        if path.startswith(prefix + "/"):
            check(name.startswith("libevo_"), f"ldd: {name} from the install prefix")
            continue
        check(not path.startswith(os.path.realpath(build)), f"ldd: {name} does not come from the build folder")
        package = package_of(path)
        check(package is not None and package in image["closure"],
              f"ldd: {name} ({path}) is in package {package}, which the runtime stage installs")
    # The libraries linked by name: their packages are named in the runtime stage, not left
    # to happen to come with another package.
    sonames = set(needed(installed_evo))
    for library in ["libevo_proto.so", "libevo_algorithms.so", "libevo_sim.so"]:
        sonames |= set(needed(os.path.join(prefix, "lib", library)))
    paths = dict(libraries)
    for soname in sorted(sonames):
        if soname.startswith("libevo_"):
            continue
        package = package_of(paths.get(soname) or "")
        check(package in image["packages"],
              f"Dockerfile: the runtime stage names {package}, the package of {soname} that evo links")

    out = subprocess.run([installed_evo, "--version"], capture_output=True, text=True, env=env)
    check(out.returncode == 0 and "evo" in out.stdout, f"installed evo --version: {out.stdout} {out.stderr}")
    run_dir = os.path.join(scratch, "image-run")
    out = subprocess.run([installed_evo, "run", os.path.join(source, "examples/quickstart/rastrigin_ring.textproto"),
                          "--workers", "1", "--run-dir", run_dir, "--set", "budget.evaluations=400"],
                         capture_output=True, text=True, env=dict(
                             env, EVO_DDS_DOMAIN=str(dds_domain.claim(1)[0]),
                             CYCLONEDDS_URI="file://" + os.path.join(source, "deploy/cyclonedds-loopback.xml")),
                         timeout=120)
    check(out.returncode == 0 and os.path.exists(os.path.join(run_dir, "summary.json")),
          f"installed evo runs a job (rc {out.returncode}): {out.stderr[-1500:]}")
    return installed_evo


def check_dockerignore(source):
    path = os.path.join(source, ".dockerignore")
    if not check(os.path.isfile(path), ".dockerignore at the repository root (the build context)"):
        return
    patterns = dockerfile.dockerignore_patterns(path)
    for left_out in ["build/CMakeCache.txt", "build/cli/evo", "build-fuzz/x", "build-release/cli/evo",
                     "runs/rastrigin-ring/checkpoint.pb", ".git", ".git/HEAD", "python/__pycache__/x.pyc",
                     "security/ca.key"]:
        check(dockerfile.ignored(patterns, left_out), f".dockerignore: leaves out {left_out}")
    out = subprocess.run(["git", "-C", source, "ls-files"], capture_output=True, text=True)
    tracked = out.stdout.split() if out.returncode == 0 else []
    check(len(tracked) > 100, f"git ls-files in {source}: {len(tracked)} files")
    kept_out = [f for f in tracked if dockerfile.ignored(patterns, f)]
    check(not kept_out, f".dockerignore: leaves out no tracked file ({kept_out[:5]})")


# --------------------------------------------------------------------------------------------
def check_entrypoint(source, scratch, healthcheck, evo):
    """Runs deploy/evo-entrypoint.sh around the installed evo, with commands that end in each of
    evo's exit codes: `evo --version` (0), `evo status` finding no job (1), `evo validate` of a
    bad job file (2), and a running job stopped with SIGTERM (1, checkpointed)."""
    entrypoint = os.path.join(source, "deploy/evo-entrypoint.sh")
    held = os.path.join(scratch, "held")
    bad_job = os.path.join(scratch, "bad.textproto")
    with open(bad_job, "w") as f:
        f.write('name: "bad"\nproblem { name: "no.such.problem" }\n')
    domain = str(dds_domain.claim(1)[0])
    loopback = "file://" + os.path.join(source, "deploy/cyclonedds-loopback.xml")
    commands = {
        0: ["--version"],
        1: ["status", "--wait", "0.2"],
        2: ["validate", bad_job],
    }
    said = {0: "evo", 1: "no job seen", 2: "no.such.problem"}

    def start(mode, *args):
        env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
        env.update(EVO_BIN=evo, EVO_HELD_FILE=held, EVO_DDS_DOMAIN=domain, CYCLONEDDS_URI=loopback)
        env.pop("EVO_ON_BAD_INPUT", None)
        if mode is not None:
            env["EVO_ON_BAD_INPUT"] = mode
        return subprocess.Popen([entrypoint, *args], env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, start_new_session=True)

    def stop(p, timeout):
        try:
            return p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            return p.communicate()

    def healthy():
        command = healthcheck.split("CMD", 1)[-1].strip()
        return subprocess.run(["/bin/sh", "-c", command], env=dict(os.environ, EVO_HELD_FILE=held)).returncode == 0

    for mode in [None, "exit", "hold"]:
        for code in [0, 1] + ([2] if mode != "hold" else []):
            p = start(mode, *commands[code])
            out, err = stop(p, 30)
            check(p.returncode == code and said[code] in out + err,
                  f"entrypoint (EVO_ON_BAD_INPUT={mode}): evo {' '.join(commands[code])} exits {code} "
                  f"and the entrypoint passes it on (got {p.returncode}: {(out + err)[-300:]!r})")
    check(not os.path.exists(held), "entrypoint: no held file after exits other than 2")

    # Forwarded SIGTERM: a running job checkpoints and exits 1 (a restart resumes it).
    run_dir = os.path.join(scratch, "entrypoint-run")
    p = start("hold", "run", os.path.join(source, "examples/quickstart/rastrigin_ring.textproto"),
              "--workers", "1", "--run-dir", run_dir, "--set", "budget.evaluations=100000000")
    checkpoint = os.path.join(run_dir, "checkpoint.pb")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not os.path.exists(checkpoint) and p.poll() is None:
        time.sleep(0.2)
    check(os.path.exists(checkpoint), f"entrypoint (hold): the job runs and checkpoints ({checkpoint})")
    p.send_signal(signal.SIGTERM)
    out, err = stop(p, 60)
    check(p.returncode == 1 and "INTERRUPTED" in out,
          f"entrypoint (hold): SIGTERM reaches evo, which stops the job and exits 1, passed on "
          f"(got {p.returncode}, {out[-300:]!r})")
    check(not os.path.exists(held), "entrypoint (hold): no held file after an interrupted job")
    try:  # whatever is left of the job (only when the checks above failed)
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass

    # Exit 2 under hold: up, held file written, unhealthy; stopped: exit 2, nothing left.
    with open(held, "w") as f:
        f.write("stale")
    check(not healthy(), "HEALTHCHECK: unhealthy while the held file exists")
    p = start("hold", *commands[2])
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (not os.path.exists(held) or open(held).read() == "stale"):
        time.sleep(0.1)
    time.sleep(2)
    check(p.poll() is None, f"entrypoint (hold): evo's exit 2 does not end the container (rc {p.poll()})")
    reason = open(held).read() if os.path.exists(held) else ""
    check("evo exited 2" in reason, f"entrypoint (hold): the held file says why: {reason!r}")
    check(not healthy(), "HEALTHCHECK: unhealthy while held")
    p.send_signal(signal.SIGTERM)
    out, err = stop(p, 10)
    check(p.returncode == 2, f"entrypoint (hold): stopped, it exits 2 (got {p.returncode})")
    check("holding instead of exiting" in err and said[2] in out + err,
          f"entrypoint (hold): evo's error and the reason for holding are logged: {err!r}")
    time.sleep(0.5)
    try:
        os.killpg(p.pid, 0)
        check(False, "entrypoint (hold): its sleep is gone when it is stopped")
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    # Started again (a restarted container keeps /tmp): the stale reason goes.
    p = start("hold", *commands[0])
    stop(p, 30)
    check(p.returncode == 0 and not os.path.exists(held), "entrypoint (hold): a new start removes the held file")
    check(healthy(), "HEALTHCHECK: healthy without a held file")

    p = start("sometimes", *commands[0])
    _, err = stop(p, 30)
    check(p.returncode == 2 and "EVO_ON_BAD_INPUT" in err, "entrypoint: an unknown EVO_ON_BAD_INPUT is refused")


def main():
    evo, source, build, scratch = (os.path.abspath(a) for a in sys.argv[1:5])
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    image = check_dockerfile(source)
    if image is not None:
        installed_evo = check_runtime_component(source, build, scratch, image)
        if installed_evo is not None:
            check_entrypoint(source, scratch, image["healthcheck"], installed_evo)
    check_dockerignore(source)
    if FAILURES:
        print(f"check_deploy_image: {len(FAILURES)} failures", flush=True)
        return 1
    print("check_deploy_image: PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
