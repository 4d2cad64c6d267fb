#!/bin/sh
# The README's install command, verbatim, on a fresh build directory: configure SOURCE_DIR into
# WORK/build, run the command's text from WORK with HOME=WORK (so "$HOME/.local" is
# WORK/.local), then check that the prefix holds the library, the headers, the CMake package and
# the pkg-config file. Usage: install_command_test.sh SOURCE_DIR WORK
set -eu
source_dir=$1
work=$2
command=$(awk '$0 == "<!-- install-command -->" {getline; getline; print; exit}' "$source_dir/README.md")
if [ -z "$command" ]; then
  echo "install_command_test: no <!-- install-command --> block in README.md" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work"
cd "$work"
cmake -S "$source_dir" -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > configure.log
echo "+ $command"
HOME=$work sh -c "$command" > install.log
prefix=$work/.local
for file in lib/liblookahead_core.a lib/liblookahead_reporting.a include/lookahead/version.h lib/cmake/lookahead/lookaheadConfig.cmake \
            lib/cmake/lookahead/lookaheadTargets.cmake lib/pkgconfig/lookahead.pc; do
  if [ ! -f "$prefix/$file" ]; then
    echo "install_command_test: $prefix/$file was not installed" >&2
    exit 1
  fi
done
echo "install_command_test: the README's install command installed into $prefix"
