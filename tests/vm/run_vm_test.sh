#!/usr/bin/env bash
# Runs a guest script on a real Linux CAN stack: Debian's stock kernel under qemu-system-x86_64 (TCG unless
# /dev/kvm is usable), an initramfs with busybox, the CAN modules, can-utils and the binaries passed in.
# The guest init loads the modules, creates the vcan interfaces, runs the script with $OUT as its working
# directory and sends $OUT back to the host over a second serial port (tar | gzip | base64 between markers);
# the script's exit status comes back as a marker line on the console.
#
# Usage: run_vm_test.sh --script FILE [options]
#   --script FILE      guest script, run by busybox sh in the guest (required)
#   --bin FILE         host binary put in /opt/diffbot/bin (repeatable); dynamic ones get their ldd libraries
#   --file SRC[=DEST]  extra file put at DEST in the guest (default /opt/diffbot/share/<basename>)
#   --module NAME[:PARAMS]
#                      extra kernel module loaded after the CAN ones, with its dependencies (repeatable);
#                      PARAMS are its insmod parameters, e.g. 'vivid:n_devs=2 node_types=0x101,0x101'
#   --vcan NAME        vcan interface created and set up before the script (repeatable; default vcan0)
#   --out DIR          host directory that receives the guest's $OUT files (default <work dir>/out)
#   --console FILE     copy of the serial console log (default <work dir>/console.log)
#   --cache DIR        kernel package cache (default $DIFFBOT_VM_CACHE, else <repo>/build/vm-cache)
#   --timeout SEC      limit for the whole VM run (default 150); the script gets SEC-25 inside the guest
#   --mem SIZE         guest memory (default 512M)
#   --smp N            guest CPUs (default 1; more than one runs TCG multi-threaded, one host thread each)
#   --cpu MODEL        QEMU CPU model under TCG (default QEMU's, qemu64)
#   --keep             keep the work directory
#
# Exit status: 0 guest script passed; 1 guest script failed; 2 bad usage; 3 VM set-up failed (kernel
# package, modules, initramfs); 4 the VM did not finish (boot failure, panic, timeout); 5 the guest's files
# could not be recovered.
#
# Environment in the guest: OUT (results directory, also the working directory), BIN=/opt/diffbot/bin,
# SHARE=/opt/diffbot/share, PATH starting with $BIN, DIFFBOT_VM=1.
set -euo pipefail

readonly kBegin='@@DIFFBOT-OUT-BEGIN@@'
readonly kEnd='@@DIFFBOT-OUT-END@@'
readonly kExit='@@DIFFBOT-VM-EXIT@@'
readonly kCanModules=(can can-raw can-dev vcan)
readonly kCanUtils=(candump cansend canplayer cangen)

repo_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
script=""
bins=()
files=()
extra_modules=()
vcans=()
out_dir=""
console_copy=""
cache_dir="${DIFFBOT_VM_CACHE:-${repo_dir}/build/vm-cache}"
timeout_s=150
mem="512M"
smp=1
cpu=""
keep=0

log() { echo "run_vm_test: $*" >&2; }
usage_error() {
  log "$*"
  log "usage: run_vm_test.sh --script FILE [--bin FILE]... [--file SRC[=DEST]]... [--module NAME]..."
  log "       [--vcan NAME]... [--out DIR] [--console FILE] [--cache DIR] [--timeout SEC] [--mem SIZE] [--smp N] [--cpu MODEL] [--keep]"
  exit 2
}
fail() {
  local code="$1"
  shift
  log "$*"
  exit "$code"
}

while [ $# -gt 0 ]; do
  case "$1" in
    --script) [ $# -ge 2 ] || usage_error "--script needs a file"; script="$2"; shift 2 ;;
    --bin) [ $# -ge 2 ] || usage_error "--bin needs a file"; bins+=("$2"); shift 2 ;;
    --file) [ $# -ge 2 ] || usage_error "--file needs SRC[=DEST]"; files+=("$2"); shift 2 ;;
    --module) [ $# -ge 2 ] || usage_error "--module needs a name"; extra_modules+=("$2"); shift 2 ;;
    --vcan) [ $# -ge 2 ] || usage_error "--vcan needs a name"; vcans+=("$2"); shift 2 ;;
    --out) [ $# -ge 2 ] || usage_error "--out needs a directory"; out_dir="$2"; shift 2 ;;
    --console) [ $# -ge 2 ] || usage_error "--console needs a file"; console_copy="$2"; shift 2 ;;
    --cache) [ $# -ge 2 ] || usage_error "--cache needs a directory"; cache_dir="$2"; shift 2 ;;
    --timeout) [ $# -ge 2 ] || usage_error "--timeout needs seconds"; timeout_s="$2"; shift 2 ;;
    --mem) [ $# -ge 2 ] || usage_error "--mem needs a size"; mem="$2"; shift 2 ;;
    --smp) [ $# -ge 2 ] || usage_error "--smp needs a number"; smp="$2"; shift 2 ;;
    --cpu) [ $# -ge 2 ] || usage_error "--cpu needs a model"; cpu="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) usage_error "unknown argument '$1'" ;;
  esac
done

[ -n "$script" ] || usage_error "--script is required"
[ -f "$script" ] || usage_error "guest script '$script' not found"
[[ "$timeout_s" =~ ^[0-9]+$ ]] && [ "$timeout_s" -ge 30 ] || usage_error "--timeout '$timeout_s' must be >= 30 s"
[[ "$smp" =~ ^[1-8]$ ]] || usage_error "--smp '$smp' must be 1..8"
for b in "${bins[@]+"${bins[@]}"}"; do [ -f "$b" ] && [ -x "$b" ] || usage_error "binary '$b' not found or not executable"; done
for f in "${files[@]+"${files[@]}"}"; do
  [ -f "${f%%=*}" ] || usage_error "file '${f%%=*}' not found"
  [ "${f#*=}" = "$f" ] || [[ "${f#*=}" == /* ]] || usage_error "destination '${f#*=}' of --file must be an absolute path"
done
for v in "${vcans[@]+"${vcans[@]}"}"; do [[ "$v" =~ ^[A-Za-z0-9_.-]{1,15}$ ]] || usage_error "bad interface name '$v'"; done
[ "${#vcans[@]}" -gt 0 ] || vcans=(vcan0)

for tool in qemu-system-x86_64 apt-get apt-cache dpkg-deb cpio gzip modinfo base64 flock timeout; do
  command -v "$tool" >/dev/null || fail 3 "'$tool' not found (Debian packages: qemu-system-x86 cpio kmod apt dpkg)"
done
busybox_bin="$(command -v busybox || true)"
[ -n "$busybox_bin" ] && ! ldd "$busybox_bin" >/dev/null 2>&1 || fail 3 "a static busybox is needed (package busybox-static)"
for u in "${kCanUtils[@]}"; do command -v "$u" >/dev/null || fail 3 "'$u' not found (package can-utils)"; done

work="$(mktemp -d "${TMPDIR:-/tmp}/diffbot-vm.XXXXXX")"
cleanup() { if [ "$keep" -eq 1 ]; then log "work directory kept: $work"; else rm -rf "$work"; fi; }
trap cleanup EXIT
[ -n "$out_dir" ] || out_dir="$work/out"
[ -n "$console_copy" ] || console_copy="$work/console.log"

# --- (a) kernel package: fetched once per version into the cache, reused after --------------------------
mkdir -p "$cache_dir"
exec 9>"$cache_dir/.lock"
flock -w 300 9 || fail 3 "cache '$cache_dir' is locked by another run"

kernel_package_name() {
  # apt-cache takes seconds on a busy machine; its answer only changes when the apt lists do.
  local memo="$cache_dir/.kernel-package" lists=/var/lib/apt/lists name
  if [ -s "$memo" ] && [ -d "$lists" ] && [ "$memo" -nt "$lists" ]; then
    cat "$memo"
    return
  fi
  name="$(apt-cache depends linux-image-amd64 2>/dev/null | sed -n 's/^ *Depends: \(linux-image-[0-9].*\)$/\1/p;T;q')"
  if [ -n "$name" ]; then echo "$name" | tee "$memo"; fi
}
kernel_pkg="$(kernel_package_name)"
if [ -z "$kernel_pkg" ] && [ "$(id -u)" -eq 0 ] && ! ls "$cache_dir"/linux-image-*.deb >/dev/null 2>&1; then
  log "no apt lists: running apt-get update"
  apt-get update -q >"$work/apt-update.log" 2>&1 || { tail -5 "$work/apt-update.log" >&2; log "apt-get update failed"; }
  kernel_pkg="$(kernel_package_name)"
fi
if [ -z "$kernel_pkg" ]; then
  # No apt lists (offline machine): fall back to the newest package already cached.
  kernel_pkg="$(ls "$cache_dir" 2>/dev/null | sed -n 's/^\(linux-image-[0-9][^_]*\)_.*\.deb$/\1/p' | sort -V | tail -1)"
  [ -n "$kernel_pkg" ] || fail 3 "cannot name the kernel package: 'apt-cache depends linux-image-amd64' gave nothing (run apt-get update) and nothing is cached in '$cache_dir'"
  log "apt lists unavailable, using cached $kernel_pkg"
fi
deb="$(ls "$cache_dir/${kernel_pkg}"_*.deb 2>/dev/null | sort -V | tail -1 || true)"
if [ -z "$deb" ]; then
  log "downloading $kernel_pkg into $cache_dir"
  if (cd "$cache_dir" && apt-get download -q "$kernel_pkg" >"$work/apt.log" 2>&1); then
    deb="$(ls "$cache_dir/${kernel_pkg}"_*.deb 2>/dev/null | sort -V | tail -1 || true)"
    [ -n "$deb" ] || fail 3 "apt-get download $kernel_pkg left no .deb in '$cache_dir'"
    # A new kernel version replaces the old ones in the cache.
    for old in "$cache_dir"/linux-image-*; do
      case "$old" in "$deb" | "${deb%.deb}") ;; *) rm -rf "$old" ;; esac
    done
  else
    tail -5 "$work/apt.log" >&2
    # Offline with an older kernel cached: a kernel that boots beats no test.
    deb="$(ls "$cache_dir"/linux-image-[0-9]*.deb 2>/dev/null | sort -V | tail -1 || true)"
    [ -n "$deb" ] || fail 3 "apt-get download $kernel_pkg failed and nothing is cached in '$cache_dir'"
    kernel_pkg="$(basename "$deb" | cut -d_ -f1)"
    log "download failed, using cached $kernel_pkg"
  fi
fi
kdir="$cache_dir/$(basename "$deb" .deb)"
if [ ! -f "$kdir/.complete" ]; then
  rm -rf "$kdir" && mkdir -p "$kdir"
  dpkg-deb --fsys-tarfile "$deb" | tar -t >"$kdir/contents.txt" || fail 3 "cannot list '$deb'"
  vmlinuz_path="$(grep -m1 -E '^\./boot/vmlinuz-' "$kdir/contents.txt")"
  [ -n "$vmlinuz_path" ] || fail 3 "no vmlinuz in '$deb'"
  # One pass for the kernel and the module folders the CAN tests use; other modules are extracted on demand.
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$kdir" --wildcards "$vmlinuz_path" './lib/modules/*/kernel/net/can/*' \
    './lib/modules/*/kernel/drivers/net/can/*' './lib/modules/*/kernel/net/sched/*' ||
    fail 3 "cannot extract the kernel and CAN modules from '$deb'"
  ln -sf "${vmlinuz_path#./}" "$kdir/vmlinuz"
  touch "$kdir/.complete"
fi
kver="$(sed -n 's|^\./lib/modules/\([^/]*\)/kernel/.*|\1|p;T;q' "$kdir/contents.txt")"
[ -n "$kver" ] || fail 3 "no modules in '$deb'"

# Module path by name ('-' and '_' are the same in module names); extracted from the package on first use.
module_path() {
  local name="${1//-/[-_]}"
  grep -m1 -E "^\./lib/modules/[^/]+/kernel/.*/${name}\.ko(\.xz|\.zst|\.gz)?$" "$kdir/contents.txt" || true
}
ordered_modules=()
declare -A module_seen=() module_params=()
add_module() {  # depth-first: dependencies first
  local name="${1//_/-}" path dep deps
  [ -z "${module_seen[$name]:-}" ] || return 0
  module_seen[$name]=1
  path="$(module_path "$name")"
  [ -n "$path" ] || fail 3 "kernel module '$1' not in $kernel_pkg"
  if [ ! -f "$kdir/$path" ]; then
    dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$kdir" "$path" || fail 3 "cannot extract $path"
  fi
  case "$path" in *.ko) ;; *) fail 3 "module '$path' is compressed; busybox insmod needs plain .ko" ;; esac
  deps="$(modinfo -F depends "$kdir/$path" 2>/dev/null | tr ',' ' ')"
  for dep in $deps; do add_module "$dep"; done
  ordered_modules+=("$path")
}
for m in "${kCanModules[@]}" "${extra_modules[@]+"${extra_modules[@]}"}"; do
  if [ "${m#*:}" != "$m" ]; then
    [[ "${m#*:}" =~ ^[A-Za-z0-9_.,=\ -]*$ ]] || fail 2 "bad module parameters '${m#*:}'"
    module_params[${m%%:*}]="${m#*:}"
  fi
  add_module "${m%%:*}"
done
flock -u 9

# --- (b) initramfs ------------------------------------------------------------------------------------
root="$work/root"
mkdir -p "$root"/{bin,sbin,etc/diffbot,proc,sys,dev,tmp,out,opt/diffbot/bin,opt/diffbot/share,lib/modules}
cp "$busybox_bin" "$root/bin/busybox"
: >"$root/etc/diffbot/modules"
for path in "${ordered_modules[@]}"; do
  cp "$kdir/$path" "$root/lib/modules/"
  name="$(basename "$path" .ko)"
  echo "/lib/modules/$(basename "$path") ${module_params[$name]:-${module_params[${name//-/_}]:-}}" >>"$root/etc/diffbot/modules"
done
printf '%s\n' "${vcans[@]}" >"$root/etc/diffbot/vcans"
echo "$((timeout_s - 25))" >"$root/etc/diffbot/script_timeout"

copy_with_libs() {  # $1 binary, $2 destination directory in the guest
  cp -L "$1" "$root$2/"
  local lib
  if ldd "$1" >/dev/null 2>&1; then
    for lib in $(ldd "$1" | grep -oE '/[^ ]+' | sort -u); do
      [ -f "$root$lib" ] && continue
      mkdir -p "$root$(dirname "$lib")"
      cp -L "$lib" "$root$lib"
    done
  fi
}
for u in "${kCanUtils[@]}"; do copy_with_libs "$(command -v "$u")" /bin; done
for b in "${bins[@]+"${bins[@]}"}"; do copy_with_libs "$b" /opt/diffbot/bin; done
for f in "${files[@]+"${files[@]}"}"; do
  src="${f%%=*}"
  if [ "$src" != "$f" ]; then dest="${f#*=}"; else dest="/opt/diffbot/share/$(basename "$src")"; fi
  mkdir -p "$root$(dirname "$dest")"
  cp -L "$src" "$root$dest"
done
cp "$script" "$root/opt/diffbot/guest.sh"

cat >"$root/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox mkdir -p /usr/bin /usr/sbin
/bin/busybox --install -s
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
exec </dev/null >/dev/console 2>&1
dmesg -n 1
status=0
say() { echo "diffbot-vm: $*"; }
while read -r m params; do
  # shellcheck disable=SC2086 # the parameters are separate words
  insmod "$m" $params || { say "insmod $m $params failed"; status=120; }
done </etc/diffbot/modules
if [ "$status" -eq 0 ]; then
  for v in $(cat /etc/diffbot/vcans); do
    { ip link add dev "$v" type vcan && ip link set "$v" up; } || { say "cannot create $v"; status=121; }
  done
fi
if [ "$status" -eq 0 ]; then
  export OUT=/out BIN=/opt/diffbot/bin SHARE=/opt/diffbot/share DIFFBOT_VM=1
  export PATH=/opt/diffbot/bin:/bin:/sbin:/usr/bin:/usr/sbin
  say "running guest script"
  cd /out
  timeout -s KILL "$(cat /etc/diffbot/script_timeout)" sh /opt/diffbot/guest.sh
  status=$?
  cd /
fi
stty -F /dev/ttyS1 raw -echo 2>/dev/null
{ echo "@@DIFFBOT-OUT-BEGIN@@"; tar -c -C /out . | gzip -1 | base64; echo "@@DIFFBOT-OUT-END@@"; } >/dev/ttyS1
echo "@@DIFFBOT-VM-EXIT@@ $status"
sync
reboot -f
INIT
chmod +x "$root/init"

(cd "$root" && find . | cpio -o -H newc -R 0:0 --quiet | gzip -1 >"$work/initrd.gz") || fail 3 "cannot build the initramfs"

# --- (c) boot -----------------------------------------------------------------------------------------
# A /dev/kvm that opens is not always one that runs a guest (seen: nested virtualisation where a KVM guest
# never prints a line). Probe it once per host boot: the bare kernel prints its banner within a second under
# a working KVM, then panics for want of a root file system and QEMU exits (-no-reboot).
kvm_runs_guests() {
  [ -w /dev/kvm ] || return 1
  local stamp="$cache_dir/kvm-probe-$(cat /proc/sys/kernel/random/boot_id 2>/dev/null || echo unknown)"
  if [ ! -f "$stamp" ]; then
    timeout -k 2 15 qemu-system-x86_64 -accel kvm -cpu host -m 256 -display none -no-reboot -nic none \
      -kernel "$kdir/vmlinuz" -append "console=ttyS0 panic=-1" -serial "file:$work/kvm-probe.log" \
      -monitor none </dev/null >/dev/null 2>&1 || true
    if grep -q "Linux version" "$work/kvm-probe.log" 2>/dev/null; then echo yes >"$stamp"; else echo no >"$stamp"; fi
  fi
  [ "$(cat "$stamp")" = yes ]
}
accel=(-accel tcg)
if [ -n "$cpu" ]; then accel+=(-cpu "$cpu"); fi
if kvm_runs_guests; then
  accel=(-accel kvm -cpu host)
elif [ -w /dev/kvm ]; then
  log "/dev/kvm opens but its guest printed nothing in 15 s: running under TCG"
fi
log "booting $kernel_pkg ($(du -h "$work/initrd.gz" | cut -f1) initramfs, modules: ${kCanModules[*]}${extra_modules[*]+ ${extra_modules[*]}}, timeout ${timeout_s}s)"
start_s=$(date +%s)
set +e
timeout -k 5 "$timeout_s" qemu-system-x86_64 "${accel[@]}" -m "$mem" -smp "$smp" -display none -no-reboot -nic none \
  -kernel "$kdir/vmlinuz" -initrd "$work/initrd.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3" \
  -serial "file:$work/console.log" -serial "file:$work/data.log" -monitor none </dev/null >"$work/qemu.log" 2>&1
qemu_status=$?
set -e
elapsed_s=$(($(date +%s) - start_s))
cp "$work/console.log" "$console_copy" 2>/dev/null || true

show_console_tail() {
  log "last console lines:"
  tail -n 30 "$work/console.log" 2>/dev/null | tr -d '\r' | sed 's/^/  | /' >&2 || true
  [ -s "$work/qemu.log" ] && sed 's/^/  qemu: /' "$work/qemu.log" >&2
  return 0
}
if [ "$qemu_status" -eq 124 ] || [ "$qemu_status" -eq 137 ]; then
  show_console_tail
  fail 4 "VM timed out after ${timeout_s}s"
fi
guest_status="$(tr -d '\r' <"$work/console.log" | sed -n "s/^.*${kExit} \([0-9]*\)$/\1/p" | tail -1)"
if [ -z "$guest_status" ]; then
  show_console_tail
  fail 4 "VM ended (qemu status $qemu_status, ${elapsed_s}s) without the exit marker: boot failure or panic"
fi

# --- (d) results back -----------------------------------------------------------------------------------
mkdir -p "$out_dir"
tr -d '\r' <"$work/data.log" | sed -n "/^${kBegin}\$/,/^${kEnd}\$/p" | sed '1d;$d' >"$work/out.b64"
if ! base64 -d "$work/out.b64" | tar -xz -C "$out_dir"; then
  show_console_tail
  fail 5 "could not unpack the guest's files from the second serial port"
fi

# --- (e) verdict ----------------------------------------------------------------------------------------
log "guest script exit status $guest_status after ${elapsed_s}s; files in $out_dir: $(ls "$out_dir" | tr '\n' ' ')"
if [ "$guest_status" -ne 0 ]; then
  show_console_tail
  exit 1
fi
exit 0
