# Debian 12 booted in a container, for the tests that need a real systemd: sourced by
# scripts/system-test and scripts/package-test (tests/system/README.md).
#
#   ct_init NAME          a run directory /var/tmp/NAME.XXXXXX ($RUN; $ROOT the container's root),
#                         removed at exit unless a step failed or $SHADESCAN_SYSTEM_TEST_KEEP = 1
#   ct_tools              mmdebstrap and systemd-nspawn, installed if missing
#   ct_rootfs PREFIX BASE PACKAGES
#                         an mmdebstrap'd bookworm (minbase + BASE, comma-separated, + PACKAGES, one
#                         a line) cached in $CACHE/PREFIX-<hash of the lists> ($LOWER); older trees
#                         of the same PREFIX are removed
#   ct_overlay            $ROOT: an overlay over $LOWER (or a copy), so that runs share nothing
#   ct_boot [NSPAWN_ARG]...
#                         boots $ROOT (systemd-nspawn --boot), waits for is-system-running
#   in_ct CMD...          runs CMD in the container (nsenter into PID 1's namespaces)
#   ct_poweroff           powers the container off and waits for it to end
#
# The caller sets `set -uo pipefail` and reports with say/pass/fail/fatal; the exit status is 0
# only if no step failed.

SUITE=bookworm
MIRRORS=("deb http://deb.debian.org/debian $SUITE main"
         "deb http://deb.debian.org/debian $SUITE-updates main"
         "deb http://deb.debian.org/debian-security $SUITE-security main")
CACHE=${SHADESCAN_SYSTEM_TEST_CACHE:-/var/cache/shadescan-system-test}
T0=$SECONDS
FAILED=0
CT_NAME=
RUN=
ROOT=
LOWER=
NSPAWN_PID=
LEADER=

say() { printf '[%4ds] %s\n' $((SECONDS - T0)) "$*"; }
pass() { say "PASS  $*"; }
fail() { say "FAIL  $*"; FAILED=1; }
# A failed step after which nothing else can be tested.
fatal() { fail "$*"; exit 1; }

ct_cleanup() {
  local rc=$?
  if [[ -n $NSPAWN_PID ]] && kill -0 "$NSPAWN_PID" 2>/dev/null; then
    kill -TERM "$NSPAWN_PID" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$NSPAWN_PID" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$NSPAWN_PID" 2>/dev/null
  fi
  [[ -n $ROOT ]] && mountpoint -q "$ROOT" && umount "$ROOT"
  if [[ $FAILED -ne 0 || $rc -ne 0 || ${SHADESCAN_SYSTEM_TEST_KEEP:-0} == 1 ]]; then
    say "logs kept in $RUN"
  else
    rm -rf "$RUN"
  fi
  if [[ $FAILED -eq 0 && $rc -eq 0 ]]; then say "$CT_NAME: PASS"; else say "$CT_NAME: FAIL"; fi
  exit $(( FAILED || rc ))
}

ct_init() {
  CT_NAME=$1
  [[ $(id -u) -eq 0 ]] || { echo "$CT_NAME: run as root" >&2; exit 2; }
  RUN=$(mktemp -d "/var/tmp/shadescan-$CT_NAME.XXXXXX")
  ROOT=$RUN/root
  trap ct_cleanup EXIT
  trap 'exit 130' INT TERM
}

ct_tools() {
  local missing=()
  command -v mmdebstrap >/dev/null || missing+=(mmdebstrap)
  command -v systemd-nspawn >/dev/null || missing+=(systemd-container)
  if ((${#missing[@]})); then
    say "installing ${missing[*]}"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" \
      >"$RUN/apt.log" 2>&1 || fatal "apt-get install ${missing[*]} (see $RUN/apt.log)"
  fi
  pass "tools: mmdebstrap, systemd-nspawn"
}

ct_rootfs() {
  local prefix=$1 base=$2 packages=$3 key include
  key=$(printf '%s\n' "$SUITE" "$base" "${MIRRORS[@]}" "$packages" | sha256sum | cut -c1-16)
  LOWER=$CACHE/$prefix-$key
  if [[ -d $LOWER ]]; then
    pass "rootfs: cached $LOWER"
    return
  fi
  include=$base
  [[ -n $packages ]] && include+=,$(paste -sd, <<<"$packages")
  say "rootfs: building $LOWER (mmdebstrap --include=$base${packages:+ and $(wc -l <<<"$packages") packages})"
  mkdir -p "$CACHE"
  rm -rf "$LOWER.tmp"
  if mmdebstrap --variant=minbase --include="$include" \
       --customize-hook='rm -f "$1"/etc/machine-id' \
       "$SUITE" "$LOWER.tmp" "${MIRRORS[@]}" >"$RUN/mmdebstrap.log" 2>&1; then
    mv "$LOWER.tmp" "$LOWER"
    # Older trees (another package list) are of no more use.
    find "$CACHE" -mindepth 1 -maxdepth 1 -name "$prefix-*" ! -name "$prefix-$key" -exec rm -rf {} +
    pass "rootfs: built in $((SECONDS - T0)) s"
  else
    tail -20 "$RUN/mmdebstrap.log"
    fatal "rootfs: mmdebstrap failed (see $RUN/mmdebstrap.log)"
  fi
}

ct_overlay() {
  mkdir -p "$ROOT" "$RUN/upper" "$RUN/work"
  if ! mount -t overlay overlay -o "lowerdir=$LOWER,upperdir=$RUN/upper,workdir=$RUN/work" "$ROOT" 2>/dev/null; then
    say "no overlayfs here: copying the tree"
    cp -a --reflink=auto "$LOWER/." "$ROOT/" || fatal "rootfs: copy"
  fi
}

in_ct() { nsenter -t "$LEADER" -a -- "$@"; }

ct_boot() {
  local machine=shadescan-$CT_NAME-$$ state pid
  setsid systemd-nspawn -q -D "$ROOT" --boot --register=no --keep-unit --machine="${machine:0:64}" \
    "$@" </dev/null >"$RUN/nspawn.log" 2>&1 &
  NSPAWN_PID=$!
  # The container's PID 1 is the nspawn process's child once that child runs systemd (nspawn
  # forks an intermediate child first, which exits).
  LEADER=
  for _ in $(seq 200); do
    kill -0 "$NSPAWN_PID" 2>/dev/null || break
    for pid in $(cat "/proc/$NSPAWN_PID/task/$NSPAWN_PID/children" 2>/dev/null); do
      [[ $(cat "/proc/$pid/comm" 2>/dev/null) == systemd ]] && LEADER=$pid
    done
    [[ -n $LEADER ]] && break
    sleep 0.1
  done
  [[ -n $LEADER ]] || { cat "$RUN/nspawn.log"; fatal "boot: systemd-nspawn did not start a container"; }

  state=
  for _ in $(seq 120); do
    state=$(in_ct timeout 2 systemctl is-system-running 2>/dev/null)
    case $state in running | degraded) break ;; esac
    sleep 0.5
  done
  case $state in
    running) pass "boot: systemd $(in_ct systemctl --version | awk 'NR==1{print $2}') is-system-running = running" ;;
    degraded)
      pass "boot: is-system-running = degraded (failed: $(in_ct systemctl --failed --plain --no-legend | awk '{print $1}' | paste -sd' '))" ;;
    *) fatal "boot: is-system-running = '${state:-no answer}' after 60 s" ;;
  esac
}

ct_poweroff() {
  in_ct systemctl poweroff >/dev/null 2>&1
  for _ in $(seq 300); do kill -0 "$NSPAWN_PID" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$NSPAWN_PID" 2>/dev/null; then
    fail "poweroff: the container still runs after 30 s"
  else
    wait "$NSPAWN_PID" 2>/dev/null
    NSPAWN_PID=
    pass "poweroff: container ended"
  fi
}
