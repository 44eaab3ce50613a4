#!/usr/bin/env bash
# `cmake --install` into a temporary prefix: the programs, data, docs, man pages, desktop
# entry, icon, metainfo and bash completion land where GNUInstallDirs says, and the installed
# kumite runs from another folder on the installed data (also after the prefix moves).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
source=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log" 2>&1 || { cat "$scratch/install.log"; fail "cmake --install failed"; exit 1; }
for f in bin/kumite bin/kumite-bench bin/kumite-netcond share/kumite/data/params.kv share/kumite/data/character.kv \
         share/doc/kumite/README.md share/applications/org.kumite.Kumite.desktop share/icons/hicolor/scalable/apps/kumite.svg \
         share/metainfo/org.kumite.Kumite.metainfo.xml share/bash-completion/completions/kumite \
         share/bash-completion/completions/kumite-bench; do
  [[ -e $prefix/$f ]] || fail "not installed: $f"
done
if command -v help2man >/dev/null; then
  for p in kumite kumite-bench kumite-netcond; do
    [[ -s $prefix/share/man/man1/$p.1.gz ]] || fail "no man page for $p"
  done
  zcat "$prefix/share/man/man1/kumite.1.gz" | grep -q 'headless' || fail "kumite.1 does not describe --headless"
  zcat "$prefix/share/man/man1/kumite.1.gz" | grep -q '^\.TH KUMITE "1"' || fail "kumite.1 has no man header"
fi
grep -q '^Exec=kumite$' "$prefix/share/applications/org.kumite.Kumite.desktop" || fail "desktop entry does not start kumite"
grep -q '<release version="[0-9]' "$prefix/share/metainfo/org.kumite.Kumite.metainfo.xml" || fail "metainfo lacks the version"
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net "$prefix/share/metainfo/org.kumite.Kumite.metainfo.xml" >"$scratch/as.log" 2>&1 ||
    fail "metainfo does not validate: $(cat "$scratch/as.log")"
fi
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$prefix/share/applications/org.kumite.Kumite.desktop" || fail "desktop entry does not validate"
fi

# The installed program, run from elsewhere, gives the build tree's line.
want=$("$build/bin/kumite" --headless --frames 60 --seed 3 --quiet)
mkdir "$scratch/elsewhere"
cd "$scratch/elsewhere" || exit 1
got=$("$prefix/bin/kumite" --headless --frames 60 --seed 3 --quiet)
[[ $got == "$want" ]] || fail "installed kumite gave '$got', the build tree '$want'"
[[ $("$prefix/bin/kumite" --version) == "$("$build/bin/kumite" --version)" ]] || fail "installed --version differs"

# It reads the installed data (not the source tree's): change it and the hash changes;
# --data still overrides.
sed -i 's/^substeps = [0-9]*/substeps = 7/' "$prefix/share/kumite/data/params.kv"
changed=$("$prefix/bin/kumite" --headless --frames 60 --seed 3 --quiet)
[[ $changed != "$want" && $changed == frame=60* ]] || fail "installed kumite did not read the installed data: '$changed'"
[[ $("$prefix/bin/kumite" --headless --frames 60 --seed 3 --quiet --data "$source/data") == "$want" ]] ||
  fail "--data does not override the installed data"
cp "$source/data/params.kv" "$prefix/share/kumite/data/params.kv"

# The tree can move: the data is found from the program's own location.
mv "$prefix" "$scratch/moved"
[[ $("$scratch/moved/bin/kumite" --headless --frames 60 --seed 3 --quiet) == "$want" ]] || fail "a moved install lost its data"

# Bash completion: commands, a command's options, and the other programs.
completion() {
  # completion WORD...: prints the candidates for the last word
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _kumite
  printf '%s\n' "${COMPREPLY[@]}"
}
PATH=$scratch/moved/bin:$PATH
# shellcheck source=/dev/null
source "$scratch/moved/share/bash-completion/completions/kumite"
[[ $(completion kumite ho) == host ]] || fail "completion of 'kumite ho': $(completion kumite ho)"
completion kumite host --po | grep -qx -- --port || fail "completion of 'kumite host --po' lacks --port"
completion kumite --head | grep -qx -- --headless || fail "completion of 'kumite --head' lacks --headless"
completion kumite --headless --fra | grep -qx -- --frames || fail "completion of 'kumite --headless --fra' lacks --frames"
completion kumite-bench pla | grep -qx planner || fail "completion of 'kumite-bench pla' lacks planner"
completion kumite-netcond --lo | grep -qx -- --loss || fail "completion of 'kumite-netcond --lo' lacks --loss"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
