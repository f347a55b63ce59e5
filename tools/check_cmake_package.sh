#!/usr/bin/env bash
# Installs the C++ core from BUILD_DIR into BUILD_DIR/prefix and builds and runs two separate
# projects against it with find_package(pigeonlcm): the core is usable onboard without Python.
#   package_consumer          links pigeonlcm::pigeon_core (every layer and the message headers);
#   control_package_consumer  links pigeonlcm::control alone, with FCL and pkg-config disabled;
#                             its compile command and link interface must name no FCL or LCM.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath -m "$1")
rm -rf "$build/prefix"
cmake --install "$build" --prefix "$build/prefix" >/dev/null

cmake -S "$root/cpp/tests/package_consumer" -B "$build/package_consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$build/prefix" >/dev/null
cmake --build "$build/package_consumer" >/dev/null
output=$("$build/package_consumer/consumer")
echo "package consumer: $output"
[[ "$output" == "U_x = -2.500" ]]

cmake -S "$root/cpp/tests/control_package_consumer" -B "$build/control_package_consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$build/prefix" >/dev/null
cmake --build "$build/control_package_consumer" >/dev/null
compile_command=$(ninja -C "$build/control_package_consumer" -t commands control_consumer | grep -- ' -c ')
echo "control package consumer compile: $compile_command"
# Each include directory of the command is looked into (its path may well say "pigeonlcm").
for directory in $(grep -oE -- '-(I|isystem) ?[^ ]+' <<<"$compile_command" | sed -E 's/^-(I|isystem) ?//'); do
  for header in fcl/fcl.h lcm/lcm.h pigeon_msgs; do
    if [ -e "$directory/$header" ]; then
      echo "control package consumer: $directory on the include path holds $header" >&2
      exit 1
    fi
  done
done
control_link_interface=$(grep INTERFACE_LINK_LIBRARIES \
  "$build/prefix/lib/cmake/pigeonlcm/pigeonlcmControlTargets.cmake")
echo "control package consumer: pigeonlcm::control${control_link_interface}"
if grep -qE '(^|[^a-z])fcl|LCM|pigeonlcm::(sim|runtime|messages)' <<<"$control_link_interface"; then
  echo "control package consumer: pigeonlcm::control links FCL or LCM" >&2
  exit 1
fi
output=$("$build/control_package_consumer/control_consumer")
echo "control package consumer: $output"
[[ "$output" == "U_x = -2.500" ]]
