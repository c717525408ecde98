#!/bin/sh
# Make sure a Vulkan driver exists; on a machine without a GPU, Mesa's lavapipe renders
# on the CPU. Installs it with apt-get when run as root, otherwise says what to install.
# Also installs Xvfb (a virtual display for the window tests) when it is missing.
set -e

has_icd() {
    for d in /usr/share/vulkan/icd.d /etc/vulkan/icd.d /usr/local/share/vulkan/icd.d; do
        if ls "$d"/*.json >/dev/null 2>&1; then
            return 0
        fi
    done
    return 1
}

need=""
has_icd || need="mesa-vulkan-drivers libvulkan1"
command -v Xvfb >/dev/null 2>&1 || need="$need xvfb"

if [ -z "$need" ]; then
    exit 0
fi

if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
    echo "sciscope: installing $need"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    # shellcheck disable=SC2086
    apt-get install -y -qq $need >/dev/null
elif ! has_icd; then
    echo "sciscope: no Vulkan driver found. Install one, for example:" >&2
    echo "    sudo apt-get install mesa-vulkan-drivers libvulkan1" >&2
    echo "(lavapipe, a CPU renderer, is enough when there is no GPU)" >&2
    exit 1
fi
