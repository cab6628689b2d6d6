# The Debian packages of tools/deps/debian-packages.txt that are not installed, space-separated
# (sourced by tools/wmr setup and tools/doctor/doctor.sh: one definition). Needs $ROOT.
missing_packages() {
  local pkgs=() p
  while read -r p; do
    [[ -z "$p" || "$p" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || pkgs+=("$p")
  done < "$ROOT/tools/deps/debian-packages.txt"
  echo "${pkgs[@]:-}"
}
