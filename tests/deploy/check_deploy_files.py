#!/usr/bin/env python3
"""Checks the deployment files in deploy/ without a container engine, then runs their commands.

Static checks: compose.yaml and every Kubernetes manifest parse as YAML and have the shape
evo needs (services / kinds, the coordinator's persistent volume, the DDS ConfigMap mounted
where CYCLONEDDS_URI points, a scalable worker Deployment); the ConfigMap's Cyclone XML is
well-formed; the systemd units parse and name the installed binary; the Dockerfile builds
from debian:12 with scripts/setup.sh and copies only files that exist.

Then every evo command these files run (compose `command`, Kubernetes `args`, systemd
`ExecStart`, the Dockerfile's CMD) is run outside a container, with container paths mapped
to a scratch folder (/jobs -> examples/quickstart/, /runs -> scratch, /etc/evo -> deploy/): one
coordinator + two workers + a monitor per deployment kind, on loopback in a private DDS
domain. Each job must finish DONE with its exact budget, and the monitor must exit with it.

Usage: check_deploy_files.py EVO_BINARY SOURCE_DIR SCRATCH_DIR [DDS_DOMAIN]
"""
import configparser
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import xml.dom.minidom

import yaml

FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print(f"check_deploy_files: FAIL: {what}", flush=True)
    return condition


def load_yaml_documents(path):
    with open(path) as f:
        return [doc for doc in yaml.safe_load_all(f) if doc is not None]


def evo_args(command):
    """The arguments after the evo binary, whatever form the command line takes."""
    words = shlex.split(command) if isinstance(command, str) else list(command)
    if words and os.path.basename(words[0]) == "evo":
        words = words[1:]
    return words


# --------------------------------------------------------------------------------------------
def check_compose(deploy):
    docs = load_yaml_documents(os.path.join(deploy, "compose.yaml"))
    if not check(len(docs) == 1, "compose.yaml: one YAML document"):
        return {}
    compose = docs[0]
    services = compose.get("services", {})
    check(set(services) >= {"coordinator", "worker", "monitor"},
          "compose.yaml: services coordinator, worker and monitor")
    commands = {}
    for name, service in services.items():
        check(service.get("build", {}).get("dockerfile") == "deploy/Dockerfile",
              f"compose.yaml: {name} builds deploy/Dockerfile")
        env = service.get("environment", {})
        check(env.get("CYCLONEDDS_URI") == "file:///etc/evo/cyclonedds-cluster.xml",
              f"compose.yaml: {name} uses the cluster DDS configuration")
        check("coordinator" in env.get("EVO_PEERS", ""), f"compose.yaml: {name} peers with the coordinator")
        check(isinstance(service.get("command"), list), f"compose.yaml: {name} has a command list")
        # Compose interpolates ${VAR:-default} from the environment of `docker compose`.
        expand = lambda word: re.sub(r"\$\{(\w+):-([^}]*)\}",
                                     lambda m: os.environ.get(m.group(1)) or m.group(2), word)
        commands[name] = [expand(w) for w in evo_args(service.get("command", []))]
    check("runs" in compose.get("volumes", {}), "compose.yaml: a named volume for the runs")
    return commands


def check_kubernetes(deploy):
    folder = os.path.join(deploy, "kubernetes")
    objects = {}
    for file in sorted(os.listdir(folder)):
        if file.endswith(".yaml"):
            for doc in load_yaml_documents(os.path.join(folder, file)):
                check({"apiVersion", "kind", "metadata"} <= set(doc), f"{file}: apiVersion, kind, metadata")
                objects[(doc["kind"], doc["metadata"]["name"])] = doc
    for needed in [("ConfigMap", "evo-dds"), ("PersistentVolumeClaim", "evo-runs"),
                   ("Service", "evo-coordinator"), ("Job", "evo-coordinator"),
                   ("Deployment", "evo-worker"), ("Deployment", "evo-monitor")]:
        check(needed in objects, f"kubernetes: {needed[0]} {needed[1]}")
    config = objects.get(("ConfigMap", "evo-dds"), {}).get("data", {}).get("cyclonedds.xml", "")
    try:
        dom = xml.dom.minidom.parseString(config)
        check(dom.getElementsByTagName("AllowMulticast")[0].firstChild.data == "false",
              "kubernetes: the DDS ConfigMap turns multicast off")
        check(len(dom.getElementsByTagName("Peer")) == 1, "kubernetes: the DDS ConfigMap lists peers")
    except Exception as error:  # noqa: BLE001 - any parse error is the finding
        check(False, f"kubernetes: the DDS ConfigMap is not well-formed XML: {error}")
    service = objects.get(("Service", "evo-coordinator"), {}).get("spec", {})
    check(service.get("clusterIP") == "None", "kubernetes: the coordinator Service is headless")
    commands = {}
    for kind, name, role in [("Job", "evo-coordinator", "coordinator"),
                             ("Deployment", "evo-worker", "worker"),
                             ("Deployment", "evo-monitor", "monitor")]:
        spec = objects.get((kind, name), {}).get("spec", {}).get("template", {}).get("spec", {})
        containers = spec.get("containers", [])
        if not check(len(containers) == 1, f"kubernetes: {name} has one container"):
            continue
        container = containers[0]
        env = {e["name"]: e.get("value") for e in container.get("env", [])}
        uri = env.get("CYCLONEDDS_URI", "")
        mounts = {m["name"]: m["mountPath"] for m in container.get("volumeMounts", [])}
        check(uri == "file://" + mounts.get("dds", "?") + "/cyclonedds.xml",
              f"kubernetes: {name} reads the DDS ConfigMap where it is mounted")
        volumes = {v["name"]: v for v in spec.get("volumes", [])}
        check(volumes.get("dds", {}).get("configMap", {}).get("name") == "evo-dds",
              f"kubernetes: {name} mounts the evo-dds ConfigMap")
        check(env.get("EVO_PEERS") == "evo-coordinator", f"kubernetes: {name} peers with the coordinator Service")
        commands[role] = evo_args(container.get("args", []))
    job_spec = objects.get(("Job", "evo-coordinator"), {}).get("spec", {}).get("template", {}).get("spec", {})
    check(any(v.get("persistentVolumeClaim", {}).get("claimName") == "evo-runs"
              for v in job_spec.get("volumes", [])), "kubernetes: the coordinator's runs are on the PVC")
    check("--restartable" in commands.get("coordinator", []),
          "kubernetes: a restarted coordinator pod resumes (--restartable)")
    return commands


def check_systemd(deploy):
    folder = os.path.join(deploy, "systemd")
    commands = {}
    for unit, role in [("evo-coordinator@.service", "coordinator"), ("evo-worker@.service", "worker")]:
        parser = configparser.ConfigParser(strict=False, interpolation=None)
        parser.optionxform = str
        parser.read(os.path.join(folder, unit))
        check(parser.has_section("Service") and parser.has_section("Install"),
              f"{unit}: [Service] and [Install] sections")
        exec_start = parser.get("Service", "ExecStart", fallback="")
        check(exec_start.startswith("/usr/local/bin/evo "), f"{unit}: runs /usr/local/bin/evo")
        check(parser.get("Service", "EnvironmentFile", fallback="") == "/etc/evo/evo.env",
              f"{unit}: reads /etc/evo/evo.env")
        commands[role] = evo_args(exec_start.replace("%i", "smoke").replace("%H", "host"))
    env = dict(line.split("=", 1) for line in open(os.path.join(folder, "evo.env"))
               if "=" in line and not line.startswith("#"))
    check(env.get("CYCLONEDDS_URI", "").strip() == "file:///etc/evo/cyclonedds-cluster.xml",
          "evo.env: the cluster DDS configuration")
    if shutil.which("systemd-analyze"):
        for unit in ["evo-coordinator@.service", "evo-worker@.service"]:
            out = subprocess.run(["systemd-analyze", "verify", os.path.join(folder, unit)],
                                 capture_output=True, text=True)
            # The binary is not installed at /usr/local/bin here: only syntax errors count.
            bad = [l for l in out.stderr.splitlines() if "Unknown" in l or "Invalid" in l]
            check(not bad, f"{unit}: systemd-analyze verify: {bad}")
    return commands


def check_dockerfile(source, deploy):
    lines = [l.strip() for l in open(os.path.join(deploy, "Dockerfile")) if l.strip() and not l.startswith("#")]
    check(lines[0] == "FROM debian:12", "Dockerfile: FROM debian:12")
    text = "\n".join(lines)
    check("bash scripts/setup.sh" in text and os.path.exists(os.path.join(source, "scripts/setup.sh")),
          "Dockerfile: builds with scripts/setup.sh")
    for path in re.findall(r"cp ((?:[\w./*-]+ )+)/", text):
        for pattern in path.split():
            check(bool(__import__("glob").glob(os.path.join(source, pattern))), f"Dockerfile: {pattern} exists")
    entry = re.search(r'ENTRYPOINT \["evo"\]', text)
    cmd = re.search(r'CMD \[(.*)\]', text)
    check(entry is not None and cmd is not None, "Dockerfile: ENTRYPOINT evo with a CMD")
    return json.loads("[" + cmd.group(1) + "]") if cmd else []


# --------------------------------------------------------------------------------------------
def map_paths(args, source, scratch, kind):
    """Container and host paths -> this machine's: the first matching prefix only."""
    prefixes = [("/etc/evo/jobs/smoke.textproto", os.path.join(scratch, "smoke.textproto")),
                ("/var/lib/evo/runs/", os.path.join(scratch, kind, "runs") + "/"),
                ("/jobs/", os.path.join(source, "examples", "quickstart") + "/"),
                ("/runs/", os.path.join(scratch, kind, "runs") + "/")]
    mapped = []
    for a in args:
        for prefix, replacement in prefixes:
            if a.startswith(prefix):
                a = replacement + a[len(prefix):]
                break
        mapped.append(a)
    return mapped


def run_deployment(kind, commands, evo, source, scratch, domain):
    """Runs one deployment's coordinator, two workers and its monitor on loopback."""
    work = os.path.join(scratch, kind)
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, EVO_DDS_DOMAIN=str(domain),
               CYCLONEDDS_URI="file://" + os.path.join(source, "deploy/cyclonedds-loopback.xml"))
    coordinator_args = map_paths(commands["coordinator"], source, scratch, kind)
    # A deployment's job file, shortened to a smoke budget with the documented --set.
    coordinator_args += ["--set", "budget.evaluations=3000", "--quiet"]
    logs = {}

    def start(name, args):
        logs[name] = open(os.path.join(work, name + ".log"), "w")
        return subprocess.Popen([evo] + args, env=env, cwd=work, stdout=logs[name], stderr=subprocess.STDOUT)

    coordinator = start("coordinator", coordinator_args)
    workers = [start(f"worker{i}", map_paths(commands["worker"], source, scratch, kind) + ["--name", f"{kind}-w{i}"]
                     + ([] if "--exit-when-done" in commands["worker"] else ["--idle-exit", "5"]))
               for i in range(2)]
    monitor = None
    if "monitor" in commands:
        monitor_args = list(commands["monitor"])
        if "--until-done" not in monitor_args:
            monitor_args += ["--until-done"]
        monitor = start("monitor", monitor_args + ["--duration", "120"])
    try:
        rc = coordinator.wait(timeout=180)
        check(rc == 0, f"{kind}: the coordinator command `{' '.join(commands['coordinator'])}` exits 0 (got {rc})")
        run_dir = coordinator_args[coordinator_args.index("--run-dir") + 1]
        if not check(os.path.exists(os.path.join(run_dir, "summary.json")), f"{kind}: a summary.json in {run_dir}"):
            print(open(os.path.join(work, "coordinator.log")).read()[-3000:])
            return
        summary = json.load(open(os.path.join(run_dir, "summary.json")))
        check(summary["state"] == "DONE" and summary["evaluations"] == 3000,
              f"{kind}: the job is DONE with exactly 3000 evaluations ({summary['state']}, {summary['evaluations']})")
        check(sum(summary["applied_by_worker"].values()) == 3000, f"{kind}: every result applied once")
        for w in workers:
            check(w.wait(timeout=60) == 0, f"{kind}: the worker command `{' '.join(commands['worker'])}` exits 0")
        if monitor is not None:
            check(monitor.wait(timeout=60) == 0, f"{kind}: the monitor command exits 0 when the job is done")
            text = open(os.path.join(work, "monitor.log")).read()
            check(summary["job"] in text, f"{kind}: the monitor showed job {summary['job']}")
        print(f"check_deploy_files: {kind}: job {summary['job']} DONE, {summary['evaluations']} evaluations, "
              f"applied {summary['applied_by_worker']}", flush=True)
    finally:
        for p in [coordinator, *workers] + ([monitor] if monitor else []):
            if p.poll() is None:
                p.kill()
        for f in logs.values():
            f.close()


def main():
    evo, source, scratch = (os.path.abspath(a) for a in sys.argv[1:4])
    domain = int(sys.argv[4]) if len(sys.argv) > 4 else 150 + os.getpid() % 60
    deploy = os.path.join(source, "deploy")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    shutil.copy(os.path.join(source, "examples/quickstart/rastrigin_ring.textproto"), os.path.join(scratch, "smoke.textproto"))

    compose = check_compose(deploy)
    kubernetes = check_kubernetes(deploy)
    systemd = check_systemd(deploy)
    docker_cmd = check_dockerfile(source, deploy)
    out = subprocess.run([evo] + docker_cmd, capture_output=True, text=True)
    check(out.returncode == 0 and "usage: evo" in out.stdout, "Dockerfile: `evo " + " ".join(docker_cmd) + "` works")

    for offset, (kind, commands) in enumerate([("compose", compose), ("kubernetes", kubernetes),
                                               ("systemd", systemd)]):
        if check({"coordinator", "worker"} <= set(commands), f"{kind}: coordinator and worker commands"):
            run_deployment(kind, commands, evo, source, scratch, domain + offset)
    if FAILURES:
        print(f"check_deploy_files: {len(FAILURES)} failures", flush=True)
        return 1
    print("check_deploy_files: PASS", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
