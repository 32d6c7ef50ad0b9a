#!/bin/sh
# The container image's entrypoint (/usr/local/bin/evo-entrypoint): runs `evo ARGS...`.
#
# evo exits 0 when the job is done, 1 when it failed or was interrupted (a restart resumes
# under --restartable) and 2 on bad input (a bad job file or flag, or a job file that no
# longer matches the run its run folder holds), which a restart cannot fix. systemd
# (RestartPreventExitStatus=2) and a Kubernetes Job (podFailurePolicy) can stop on exit 2;
# Docker's restart policies cannot filter exit codes, so a container that exits 2 under
# `restart: on-failure` would be restarted into the same error forever.
#
# EVO_ON_BAD_INPUT=hold (set by deploy/compose.yaml and the Kubernetes Deployments) closes that
# loop: on exit 2 this script logs why, writes the reason to $EVO_HELD_FILE (the image's
# HEALTHCHECK and the Deployments' readiness probes report the container unhealthy while it
# exists) and waits, idle, until it is stopped; it then exits 2. Every other exit code is
# passed on, so exit 1 is still restarted. EVO_ON_BAD_INPUT=exit (the default) runs evo in
# place of this script. EVO_BIN names the program to run (default: evo).
set -u

evo=${EVO_BIN:-evo}
held=${EVO_HELD_FILE:-/tmp/evo-held}

case "${EVO_ON_BAD_INPUT:-exit}" in
  exit) exec "$evo" "$@" ;;
  hold) ;;
  *)
    echo "evo-entrypoint: EVO_ON_BAD_INPUT must be 'exit' or 'hold', not '${EVO_ON_BAD_INPUT}'" >&2
    exit 2 ;;
esac

# A restarted container keeps its file system: the reason of an earlier hold is stale.
rm -f "$held"

# evo runs as a child so that its exit code can be looked at; SIGTERM, SIGINT and SIGHUP are
# passed on to it as SIGTERM (evo checkpoints and exits 1 on SIGTERM). A trapped signal ends
# `wait` early, so wait again until the child has really exited.
child=""
trap '[ -n "$child" ] && kill -TERM "$child" 2>/dev/null' TERM INT HUP
"$evo" "$@" &
child=$!
while :; do
  wait "$child"
  rc=$?
  kill -0 "$child" 2>/dev/null || break
done

[ "$rc" -eq 2 ] || exit "$rc"

reason="evo-entrypoint: evo exited 2 (bad input, see the error above): holding instead of exiting, so that the container is not restarted into the same error. Fix the job file, the flags or the run folder, then restart the container."
echo "$reason" >&2
echo "$reason" >"$held" 2>/dev/null || echo "evo-entrypoint: cannot write $held" >&2

sleeper=""
trap '[ -n "$sleeper" ] && kill "$sleeper" 2>/dev/null && wait "$sleeper" 2>/dev/null; exit 2' TERM INT HUP
while :; do
  sleep 3600 &
  sleeper=$!
  wait "$sleeper"
done
