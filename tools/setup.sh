#!/bin/sh
# The system packages `make test` and `make demo` need on a Debian (or Ubuntu) machine, installed
# when missing. Run as root it installs them with apt-get; run as another user it prints the exact
# command to run and stops (exit 1), so nothing fails later for a reason that is not said.
#
#   tools/setup.sh demo    python3-venv (if python3 lacks venv), Mesa's EGL/GL (headless rendering)
#   tools/setup.sh test    the same, plus Xvfb and xauth (the window tests run on a virtual display),
#                          Node.js and npm (three.js and the glTF validator, web/package-lock.json)
#                          and Debian's chromium (the viewer test drives it through Playwright)
#
# VARTENG_SETUP_EXTRA="pkg ..." adds packages to the list; VARTENG_SETUP_NO_INSTALL=1 only reports
# (as a user without root would see it). On a machine without dpkg/apt-get it says so and goes on.
set -eu
what="${1:-test}"
case "$what" in
  demo) pkgs="libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 libgl1 libgles2" ;;
  test) pkgs="libegl1 libegl-mesa0 libgl1-mesa-dri libglx-mesa0 libgl1 libgles2 xvfb xauth chromium"
        # Node.js may come from another repository that bundles npm: ask for Debian's only when missing
        command -v node >/dev/null 2>&1 || pkgs="$pkgs nodejs"
        command -v npm >/dev/null 2>&1 || pkgs="$pkgs npm" ;;
  *) echo "usage: tools/setup.sh demo|test" >&2; exit 2 ;;
esac
pkgs="$pkgs ${VARTENG_SETUP_EXTRA:-}"
py="${PY:-python3}"

if ! command -v dpkg >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
  echo "tools/setup.sh: not a Debian system (no dpkg/apt-get): install the equivalent of: $pkgs" >&2
  exit 0
fi

need=""
for p in $pkgs; do
  dpkg -s "$p" >/dev/null 2>&1 || need="$need $p"
done
# Debian's own python3 keeps venv and ensurepip in a package of their own
if ! "$py" -c "import venv, ensurepip" >/dev/null 2>&1; then
  need="$need python3-venv"
fi
[ -z "$need" ] && exit 0

need="${need# }"
cmd="apt-get install -y --no-install-recommends $need"
if [ "$(id -u)" = 0 ] && [ -z "${VARTENG_SETUP_NO_INSTALL:-}" ]; then
  echo "tools/setup.sh: installing the missing system packages: $need" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $need
  exit 0
fi
echo "make $what needs these system packages, which are not installed: $need" >&2
echo "run (as root), then make $what again:" >&2
echo "  sudo apt-get update && sudo $cmd" >&2
exit 1
