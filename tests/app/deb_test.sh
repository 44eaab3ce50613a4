#!/usr/bin/env bash
# CPack's .deb: its control fields (Depends: from the linked libraries), its contents, and
# the packaged kumite run from the unpacked tree.
# Usage: deb_test.sh BUILD_DIR
set -u
build=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

command -v dpkg-deb >/dev/null || { echo "dpkg-deb is not installed"; exit 77; }
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/out" >"$scratch/cpack.log" 2>&1 ||
  { cat "$scratch/cpack.log"; fail "cpack failed"; exit 1; }
deb=$(ls "$scratch"/out/kumite_*.deb 2>/dev/null | head -1)
[[ -n $deb ]] || { fail "no .deb made: $(ls "$scratch/out")"; exit 1; }

[[ $(dpkg-deb -f "$deb" Package) == kumite ]] || fail "package name"
[[ $(dpkg-deb -f "$deb" Version) == "$("$build/bin/kumite" --version | awk '{print $2}')" ]] || fail "package version is not kumite's"
[[ $(dpkg-deb -f "$deb" Section) == games ]] || fail "section is not games"
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libsfml-graphics libbullet3 libenet libboost-program-options libfontconfig1 libc6 libstdc++6 fontconfig; do
  [[ $depends == *"$lib"* ]] || fail "Depends: lacks $lib: $depends"
done
[[ $(dpkg-deb -f "$deb" Recommends) == *fonts-dejavu-core* ]] || fail "Recommends: lacks fonts-dejavu-core"

dpkg-deb -c "$deb" | awk '{print $6}' >"$scratch/contents"
for f in ./usr/bin/kumite ./usr/bin/kumite-bench ./usr/bin/kumite-netcond ./usr/share/kumite/data/params.kv \
         ./usr/share/kumite/data/character.kv ./usr/share/applications/org.kumite.Kumite.desktop \
         ./usr/share/icons/hicolor/scalable/apps/kumite.svg ./usr/share/metainfo/org.kumite.Kumite.metainfo.xml \
         ./usr/share/bash-completion/completions/kumite ./usr/share/doc/kumite/README.md; do
  grep -qx -- "$f" "$scratch/contents" || fail "the .deb lacks $f"
done
if command -v help2man >/dev/null; then
  grep -qx -- ./usr/share/man/man1/kumite.1.gz "$scratch/contents" || fail "the .deb lacks the man page"
fi
if grep -q '^\./usr/local/\|^\./tmp\|^\./work' "$scratch/contents"; then fail "files outside /usr: $(grep -v '^\./usr' "$scratch/contents")"; fi

# The packaged program works from its unpacked tree (stripped, on the packaged data).
dpkg-deb -x "$deb" "$scratch/root"
mkdir "$scratch/elsewhere"
cd "$scratch/elsewhere" || exit 1
want=$("$build/bin/kumite" --headless --frames 30 --seed 2 --quiet)
got=$("$scratch/root/usr/bin/kumite" --headless --frames 30 --seed 2 --quiet)
[[ $got == "$want" ]] || fail "packaged kumite gave '$got', the build '$want'"

echo "$failures failure(s)"
[[ $failures -eq 0 ]]
