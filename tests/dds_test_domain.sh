# Sourced by the DDS shell tests: holds a DDS domain of its own for this shell (as
# tests/dds_test_domain.hpp does for a test process) and exports it as ROS_DOMAIN_ID, with
# CYCLONEDDS_URI set to the loopback configuration. The lock lasts until the shell exits.
# Usage: . tests/dds_test_domain.sh  (needs flock, from util-linux)
unset ROS_DOMAIN_ID
haptictwin_dds_here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export CYCLONEDDS_URI="file://$haptictwin_dds_here/cyclonedds-loopback.xml"
for haptictwin_dds_d in $(seq 100 199); do
  haptictwin_dds_lock="/tmp/haptictwin-dds-domain-$haptictwin_dds_d.lock"
  # Created shareable (0666, whatever the umask) so that another user's tests can lock it too; one
  # that cannot be opened (another user's, made before) is skipped.
  [ -e "$haptictwin_dds_lock" ] || (umask 000 && : >>"$haptictwin_dds_lock") 2>/dev/null
  { exec {haptictwin_dds_fd}>>"$haptictwin_dds_lock"; } 2>/dev/null || continue
  if flock -n "$haptictwin_dds_fd"; then
    export ROS_DOMAIN_ID=$haptictwin_dds_d
    break
  fi
  exec {haptictwin_dds_fd}>&-
done
if [ -z "${ROS_DOMAIN_ID:-}" ]; then
  echo "dds_test_domain: every DDS test domain in [100, 200) is taken" >&2
  exit 1
fi
