#!/usr/bin/env bash
# The docs name only what exists: every relative link of README.md and
# docs/*.md (its file, and its #anchor when it points into a .md file), and
# every repository path they name in backquotes or code blocks, exists; and
# README.md is at most 260 lines.
# Usage: doc_links_test.sh SOURCE_DIR
#
# What is checked:
# - links [text](path) and ![alt](path) outside code, resolved relative to
#   the file that holds them; http(s): and mailto: links are not checked;
# - paths in `code` and in fenced code blocks that start with a top-level
#   folder of the repository (lib/ sim/ app/ test/ scripts/ data/ docs/
#   lcm_types/ .ci/) and end in a file extension or a slash, resolved
#   relative to SOURCE_DIR.
# What is skipped, by one rule each (skip_reason below):
# - outputs: paths that start with out/, build/ or build-;
# - patterns and placeholders: a path holding one of * ? < > { } [ ] | $ ...
#   or a placeholder word (NAME, X, DIR, FILE, SEED, PART, PROTOCOL,
#   CONTROLLER, K, N) between non-alphanumeric characters.
set -uo pipefail

[ $# -eq 1 ] || { echo "usage: doc_links_test.sh SOURCE_DIR" >&2; exit 2; }
root=$1
cd "$root" || { echo "doc_links: no folder $root"; exit 2; }
max_readme_lines=260
placeholder_words='NAME|X|DIR|FILE|SEED|PART|PROTOCOL|CONTROLLER|K|N'
prefixes='lib|sim|app|test|scripts|data|docs|lcm_types|\.ci'

checked=0
failures=()

# Why a path is not checked, or nothing when it is.
skip_reason() {
  case "$1" in
    out/* | build/* | build-*) echo output; return ;;
    *'*'* | *'?'* | *'<'* | *'>'* | *'{'* | *'}'* | *'['* | *']'* | *'|'* | *'$'* | *'...'*) echo pattern; return ;;
  esac
  if printf '%s\n' "$1" | grep -qE "(^|[^A-Za-z0-9])($placeholder_words)([^A-Za-z0-9]|\$)"; then
    echo placeholder
  fi
}

# The text of a markdown file outside fenced code blocks (fence lines blank).
prose() { awk '/^ *```/ { fenced = !fenced; print ""; next } { print fenced ? "" : $0 }' "$1"; }
# The text inside its fenced code blocks.
fenced() { awk '/^ *```/ { fenced = !fenced; next } fenced { print }' "$1"; }

# GitHub's anchors of a markdown file's headings: lower case; only letters,
# digits, spaces, '-' and '_' kept; spaces to '-'.
anchors() {
  prose "$1" | sed -n 's/^#\{1,6\} \{1,\}//p' | LC_ALL=C tr 'A-Z' 'a-z' |
    LC_ALL=C sed -e 's/[^a-z0-9 _\x80-\xff-]//g' -e 's/ /-/g'
}

for md in README.md docs/*.md; do
  [ -f "$md" ] || continue
  dir=$(dirname "$md")

  # Links, outside code blocks and code spans.
  while IFS= read -r link; do
    [ -n "$link" ] || continue
    case "$link" in http://* | https://* | mailto:*) continue ;; esac
    target=${link%%#*} anchor=
    [ "$target" = "$link" ] || anchor=${link#*#}
    if [ -z "$target" ]; then file=$md; else file=$dir/$target; fi
    checked=$((checked + 1))
    if [ ! -e "$file" ]; then
      failures+=("$md: link ($link): no $file")
    elif [ -n "$anchor" ] && [[ "$file" == *.md ]] && ! anchors "$file" | grep -qxF -- "$anchor"; then
      failures+=("$md: link ($link): no heading #$anchor in $file")
    fi
  done < <(prose "$md" | sed 's/`[^`]*`//g' | grep -oP '\]\(\K[^)[:space:]]+(?=\))')

  # Repository paths in code spans and code blocks.
  while IFS= read -r path; do
    [ -n "$path" ] || continue
    path=${path#./}
    path=${path%.}
    [[ "$path" == */ || "$(basename "$path")" =~ \.[A-Za-z0-9]+$ ]] || continue
    [ -z "$(skip_reason "$path")" ] || continue
    checked=$((checked + 1))
    [ -e "$path" ] || failures+=("$md: path \`$path\`: no such file or folder")
  done < <({ prose "$md" | grep -o '`[^`]*`'; fenced "$md"; } |
    grep -oP "(?<![\\w./-])(\\./)?($prefixes)/[^\\s\`\"'(),;:]*" | sort -u)
done

lines=$(wc -l < README.md)
if [ "$lines" -gt "$max_readme_lines" ]; then
  failures+=("README.md: $lines lines, over $max_readme_lines")
fi

echo "doc_links: checked $checked links and paths in README.md and docs/*.md; README.md has $lines lines"
if [ ${#failures[@]} -gt 0 ]; then
  printf 'FAIL: %s\n' "${failures[@]}"
  echo "doc_links: ${#failures[@]} failed"
  exit 1
fi
echo "doc_links: all exist"
