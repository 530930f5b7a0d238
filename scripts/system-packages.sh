#!/usr/bin/env bash
# Installs the Debian packages the tests need (one `apt-get update`, one install), only when
# one of them is missing. Called by scripts/test-all.sh; each test that needs a package
# names it here. A failure to install is a failure, never a skip.
set -euo pipefail

# Debian package -> a command or file that shows it is installed.
declare -A PACKAGES=(
  # scripts/test-firmware.sh: runs the Cortex-M4F firmware under emulation.
  [qemu-system-arm]=qemu-system-arm
  # scripts/test-firmware.sh: flash and static RAM of the firmware ELF.
  [binutils-arm-none-eabi]=arm-none-eabi-size
  [libxml2-utils]=xmllint        # tests/outputs: KML and GPX against their XSDs
  [gdal-bin]=ogrinfo             # tests/outputs: GeoJSON opens in GDAL
  [librsvg2-bin]=rsvg-convert    # tests/outputs: plot.svg renders; docs/images
  [chromium]=chromium            # tests/outputs: map.html in a headless browser
  [fonts-dejavu-core]=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf  # text in renderings
)

missing=()
for pkg in "${!PACKAGES[@]}"; do
  probe=${PACKAGES[$pkg]}
  if ! command -v "$probe" >/dev/null 2>&1 && [ ! -e "$probe" ]; then
    missing+=("$pkg")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
