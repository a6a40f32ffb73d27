#!/usr/bin/env bash
# An OpenSSH server on loopback for the tests of the ssh back ends (Debian's openssh-server): sshd
# on a free port of 127.0.0.1, a fresh host key and client key in DIR, key login for the current
# user only. It also writes DIR/ssh_config (host alias `fasttest`) and DIR/bin/ssh, a wrapper that
# adds `-F DIR/ssh_config`: put DIR/bin first in PATH and `ssh fasttest` / `rsync fasttest:...` work
# the way they do with a user's own ~/.ssh/config, and ~/.ssh is not touched.
#   bash scripts/ssh/local_sshd.sh start DIR [NAME=VALUE...]   # waits (≤ 10 s) for a login to work;
#                                   # prints the alias; NAME=VALUE: environment of the sessions (SetEnv)
#   bash scripts/ssh/local_sshd.sh stop DIR    # stops sshd by its PID file
# Exit 77 when sshd, ssh or rsync are not installed (the tests then skip).
set -euo pipefail
cmd=${1:?start|stop} dir=${2:?folder}
shift 2
case $cmd in
stop)
  [ -f "$dir/sshd.pid" ] && kill "$(cat "$dir/sshd.pid")" 2>/dev/null || true
  ;;
start)
  sshd=$(command -v sshd || echo /usr/sbin/sshd)
  for t in "$sshd" ssh ssh-keygen rsync; do
    command -v "$t" >/dev/null 2>&1 || { echo "local_sshd: $t not found (apt install openssh-server rsync)" >&2; exit 77; }
  done
  mkdir -p "$dir/bin"
  dir=$(cd "$dir" && pwd)
  chmod 700 "$dir"
  [ -d /run/sshd ] || mkdir -p /run/sshd 2>/dev/null || true
  ssh-keygen -q -t ed25519 -N '' -f "$dir/host_ed25519" <<<y >/dev/null
  ssh-keygen -q -t ed25519 -N '' -f "$dir/id_ed25519" <<<y >/dev/null
  cp "$dir/id_ed25519.pub" "$dir/authorized_keys"
  chmod 600 "$dir/authorized_keys"
  port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  user=$(id -un)
  cat > "$dir/sshd_config" <<CONF
ListenAddress 127.0.0.1
Port $port
HostKey $dir/host_ed25519
PidFile $dir/sshd.pid
AuthorizedKeysFile $dir/authorized_keys
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
AllowUsers $user
StrictModes no
UsePAM no
Subsystem sftp internal-sftp
CONF
  for kv in "$@"; do echo "SetEnv $kv" >> "$dir/sshd_config"; done
  cat > "$dir/ssh_config" <<CONF
Host fasttest
  HostName 127.0.0.1
  Port $port
  User $user
  IdentityFile $dir/id_ed25519
  IdentitiesOnly yes
  UserKnownHostsFile $dir/known_hosts
  StrictHostKeyChecking accept-new
  BatchMode yes
CONF
  printf '#!/bin/sh\nexec %s -F %s "$@"\n' "$(command -v ssh)" "$dir/ssh_config" > "$dir/bin/ssh"
  chmod +x "$dir/bin/ssh"
  "$sshd" -f "$dir/sshd_config" -E "$dir/sshd.log"
  for _ in $(seq 100); do
    "$dir/bin/ssh" fasttest true 2>/dev/null && { echo fasttest; exit 0; }
    sleep 0.1
  done
  echo "local_sshd: no login in 10 s (see $dir/sshd.log)" >&2
  exit 1
  ;;
*) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
