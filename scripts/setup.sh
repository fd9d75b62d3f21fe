#!/bin/sh
# Everything pygl_lighting needs on a Debian machine, idempotent: the system packages (Mesa EGL,
# OSMesa, glslangValidator, Xvfb for the windowed demo's test, Chromium for the WebGL2 page's test,
# a C compiler with GLFW and libepoxy for the C example host) through apt where missing, then a
# virtual environment in .venv with the package and its test, window, web and plots extras, at the versions
# constraints.txt pins (scripts/pin.sh writes it).
set -eu
cd "$(dirname "$0")/.."

need=""
for pkg in libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6 glslang-tools xvfb xdotool chromium \
           gcc pkg-config libglfw3-dev libepoxy-dev; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed" || need="$need $pkg"
done
# Debian's own python3 needs python3-venv for `python3 -m venv` to bring pip.
python3 -c "import ensurepip, venv" 2>/dev/null || need="$need python3-venv"
if [ -n "$need" ]; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    echo "setup: installing Debian packages:$need"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq $need >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install -q --disable-pip-version-check -c constraints.txt -e ".[test,window,web,plots]"
