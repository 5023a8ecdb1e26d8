#!/usr/bin/env bash
# Checks the manual pages of man/ (tests/man/CMakeLists.txt runs it through CTest):
#   - lexgrog finds each page's NAME line ("name - description", what whatis and apropos show);
#   - man --warnings=w renders each without a single groff warning (every warning class);
#   - .TH gives the project's version;
#   - shadescan(1) has a ".SS COMMAND" for every command `shadescan --help` lists, naming every
#     option and positional of `shadescan COMMAND --help` and every mode of `reconstruct --mode`,
#     and documents no command or option (a .TP tag) that does not exist;
#   - shadescand(8)'s OPTIONS name every option of `shadescand --help`, and only those;
#   - shadescan.toml(5) has a "\fBkey\fR ..." entry for every key config/config.cpp accepts
#     (the [pipeline] keys are those of `shadescan reconstruct --help`), under the .SH of its
#     table, and no entry for a key that is not accepted.
# Usage: check_pages.sh SHADESCAN SHADESCAND CONFIG_CPP VERSION PAGE...
set -uo pipefail

if [ $# -lt 5 ]; then
  echo "usage: $0 SHADESCAN SHADESCAND CONFIG_CPP VERSION PAGE..." >&2
  exit 2
fi
shadescan=$1 shadescand=$2 config_cpp=$3 version=$4
shift 4
pages=("$@")

# Documented before config.cpp accepts them (work in progress elsewhere): required to be in
# shadescan.toml(5) only once config.cpp has them, but not refused as unknown meanwhile.
pending_keys=()

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

for tool in man lexgrog; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (man-db, groff-base)" >&2; exit 1; }
done
for program in "$shadescan" "$shadescand"; do
  [ -x "$program" ] || { echo "FAIL: $program not built" >&2; exit 1; }
done

page_named() {  # the page whose file name is $1 (shadescan.1, ...)
  local p
  for p in "${pages[@]}"; do
    [ "$(basename "$p")" = "$1" ] && { echo "$p"; return 0; }
  done
  echo "FAIL: no page $1 among the pages given" >&2
  exit 1
}

# Roff source as plain text for searching: \- is -, font changes and \& go, \(dq is ".
plain() { sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' -e 's/\\&//g' -e 's/\\(dq/"/g'; }

# The lines of a page from the first line equal to $2 (a heading) to the next .SH or .SS.
block() { awk -v head="$2" '$0 == head { on = 1; next } /^\.S[HS] / { on = 0 } on' "$1"; }

# Whether text $1 holds option $2 as a whole token (-o is not part of --output, --set of --sets).
has_option() { grep -Eq -- "(^|[^A-Za-z0-9-])$2([^A-Za-z0-9-]|$)" <<<"$1"; }

# The option names of the tags (.TP's next line) in a block of plain text.
tag_options() {
  awk 'tag { print } { tag = ($0 == ".TP") }' <<<"$1" |
    grep -Eo -- '(^|[ "])--?[a-z][a-z0-9-]*' | sed 's/^[ "]//' | sort -u
}

# --- Every page: whatis line, warnings, version ----------------------------------------------
for page in "${pages[@]}"; do
  file=$(basename "$page")
  name=${file%.*}
  if ! whatis=$(lexgrog "$page" 2>&1); then
    fail "$file: lexgrog found no NAME line: $whatis"
  elif ! grep -q "^$page: \"$name - ..*\"$" <<<"$whatis"; then
    fail "$file: lexgrog's whatis line is not \"$name - description\": $whatis"
  else
    echo "$whatis"
  fi
  # Command substitution waits for every writer of the pipe: troff's warnings come after man's.
  if ! warnings=$(LC_ALL=C.UTF-8 MANWIDTH=80 man --warnings=w -E UTF-8 -l "$page" 2>&1 >/dev/null); then
    fail "$file: man failed: $warnings"
  elif [ -n "$warnings" ]; then
    fail "$file: man --warnings printed:"$'\n'"$warnings"
  fi
  grep -q "^\.TH .*\"shadescan $version\"" "$page" || fail "$file: .TH does not say \"shadescan $version\""
done

# --- shadescan(1) ----------------------------------------------------------------------------
page1=$(page_named shadescan.1)
commands=$("$shadescan" --help | awk '/^Subcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }')
[ -n "$commands" ] || fail "shadescan --help lists no command"
for cmd in $commands; do
  text=$(block "$page1" ".SS $cmd" | plain)
  if [ -z "$text" ]; then
    fail "shadescan.1: no \".SS $cmd\" for the command $cmd"
    continue
  fi
  help=$("$shadescan" "$cmd" --help)
  known=$(grep -E '^  -' <<<"$help" | awk '{ print $1 }' | tr ',' '\n' | sed 's/=.*//' | grep -- '^-')
  for opt in $known; do
    case $opt in -h | --help) continue ;; esac
    has_option "$text" "$opt" || fail "shadescan.1: $cmd's $opt is not in its .SS"
  done
  for tag in $(tag_options "$text"); do
    grep -qx -- "$tag" <<<"$known" || fail "shadescan.1: $cmd documents $tag, which it does not have"
  done
  for positional in $(awk '/^Positionals:/ { on = 1; next } on && /^  [A-Z]/ { print $1 } /^$/ { on = 0 }' <<<"$help"); do
    grep -Eqw -- "$positional" <<<"$text" || fail "shadescan.1: $cmd's $positional is not in its .SS"
  done
done
for heading in $(grep '^\.SS ' "$page1" | awk '{ print $2 }'); do
  grep -qx -- "$heading" <<<"$commands" || fail "shadescan.1: .SS $heading is not a command of shadescan"
done
# The modes and the pipeline keys, from reconstruct's --help: the lines under --mode and --set.
modes=() keys=()
option=""
while IFS= read -r line; do
  if [[ $line =~ ^\ \ (-[^ ]*) ]]; then
    option=${BASH_REMATCH[1]}
  elif [[ $line =~ ^\ {20,}([a-z][a-z0-9_-]*):\  ]]; then
    case $option in
      --mode) modes+=("${BASH_REMATCH[1]}") ;;
      --set) keys+=("${BASH_REMATCH[1]}") ;;
    esac
  fi
done < <("$shadescan" reconstruct --help)
[ ${#modes[@]} -gt 0 ] || fail "shadescan reconstruct --help lists no mode"
[ ${#keys[@]} -gt 0 ] || fail "shadescan reconstruct --help lists no --set key"
reconstruct=$(block "$page1" ".SS reconstruct" | plain)
for mode in "${modes[@]}"; do
  grep -qx -- ".B $mode" <<<"$reconstruct" || fail "shadescan.1: mode $mode is not a tag under --mode"
done
options=$(block "$page1" ".SH OPTIONS" | plain)
known=$("$shadescan" --help | grep -E '^  -' | awk '{ print $1 }' | tr ',' '\n' | sed 's/=.*//')
for opt in $known; do
  has_option "$options" "$opt" || fail "shadescan.1: $opt is not in OPTIONS"
done
for tag in $(tag_options "$options"); do
  grep -qx -- "$tag" <<<"$known" || fail "shadescan.1: OPTIONS documents $tag, which shadescan does not have"
done

# --- shadescand(8) ---------------------------------------------------------------------------
page8=$(page_named shadescand.8)
options=$(block "$page8" ".SH OPTIONS" | plain)
known=$("$shadescand" --help | grep -E '^  -' | awk '{ print $1 }' | tr ',' '\n' | sed 's/=.*//')
[ -n "$known" ] || fail "shadescand --help lists no option"
for opt in $known; do
  has_option "$options" "$opt" || fail "shadescand.8: $opt is not in OPTIONS"
done
for tag in $(tag_options "$options"); do
  grep -qx -- "$tag" <<<"$known" || fail "shadescand.8: OPTIONS documents $tag, which shadescand does not have"
done

# --- shadescan.toml(5) -----------------------------------------------------------------------
page5=$(page_named shadescan.toml.5)
# A function's body in config.cpp: from the line starting "TYPE NAME(" to the "}" at column 0.
body() { awk -v f="$1(" 'index($0, f) == 1 { on = 1 } on { print } on && /^}/ { exit }' "$config_cpp"; }
# The quoted names of r.only(...)'s list of known keys in a function's body.
only_keys() { body "$1" | awk '/r\.only\(/ { on = 1 } on { print } on && /\);/ { exit }' | grep -o '"[a-z_]*"' | tr -d '"'; }
tables=$(body 'Config parse_config' | grep -o 'key != "[a-z_]*"' | grep -o '"[a-z_]*"' | tr -d '"')
declare -A accepted=()
for key in $(only_keys 'void read_source'); do accepted[source.$key]=1; done
for key in $(only_keys 'void read_output'); do accepted[output.$key]=1; done
for key in $(body 'void read_pipeline' | grep -o 'key.str() == "[a-z_]*"' | grep -o '"[a-z_]*"' | tr -d '"') "${keys[@]}"; do
  accepted[pipeline.$key]=1
done
for table in $tables; do
  n=0
  for k in "${!accepted[@]}"; do [[ $k == "$table".* ]] && n=$((n + 1)); done
  [ "$n" -gt 0 ] || fail "found no key of [$table] in $config_cpp: has its parsing changed?"
done
[ "$(wc -w <<<"$tables")" -ge 3 ] || fail "found $(wc -w <<<"$tables") tables in $config_cpp, not 3"
# The lines under the .SH whose heading names [table], to the next .SH.
table_block() { awk -v t="[$1]" '/^\.SH / { on = index($0, t) > 0; next } on' "$page5"; }
for table in $tables; do
  entries=$(table_block "$table" | grep -o '^\\fB[a-z_]*\\fR\( \|$\)' | sed -e 's/^\\fB//' -e 's/\\fR *$//')
  grep -qF "[$table]" <<<"$(grep '^\.SH ' "$page5")" || fail "shadescan.toml.5: no .SH for [$table]"
  for k in "${!accepted[@]}"; do
    [[ $k == "$table".* ]] || continue
    grep -qx -- "${k#"$table".}" <<<"$entries" || fail "shadescan.toml.5: no entry \"\\fB${k#"$table".}\\fR ...\" under [$table] for $k"
  done
  for entry in $entries; do
    [ -n "${accepted[$table.$entry]:-}" ] && continue
    [[ " ${pending_keys[*]} " == *" $table.$entry "* ]] && continue
    fail "shadescan.toml.5: [$table] documents $entry, which $config_cpp does not accept"
  done
done
pipeline=$(table_block pipeline | plain)
for mode in "${modes[@]}"; do
  grep -qF -- "\"$mode\"" <<<"$pipeline" || fail "shadescan.toml.5: mode \"$mode\" is not under [pipeline]"
done

if [ "$failures" -gt 0 ]; then
  echo "$failures failures" >&2
  exit 1
fi
echo "man pages: ${#pages[@]} pages, $(wc -w <<<"$commands") commands, ${#accepted[@]} configuration keys checked"
