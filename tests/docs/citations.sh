#!/usr/bin/env bash
# Every citation of a repository document resolves, and nothing refers to the reference notes
# outside the repository.
#
#   bash tests/docs/citations.sh [SOURCE_DIR]      (ctest: "docs: ..."; exit 0 ok, 1 with a list)
#
# Over the tracked files (git ls-files; without git, every file under SOURCE_DIR):
#   1. a cited path ending in .md whose directory is in the tree (docs/theory.md,
#      tests/README.md, ...; also a relative markdown link in a .md file) must be a tracked file;
#      a bare name starting with a capital (README.md) must exist beside the citing file or at the
#      top. Paths into directories the tree does not have (fits/out/..., DIR/report.md) are
#      outputs, and FILE.md a usage line's placeholder: neither is checked.
#   2. what follows a cited document must be one of its headings:
#        a section number or a list / range of them  docs/theory.md 3.5 | , section 6.3 | 7.1-7.4 |
#                                                     table 9 | 1.2 vs 1.5 | 1.4 / 2.1 | 4.5, 6.3
#        "open point N" anywhere on such a line       heading N of docs/theory.md
#        preamble                                     a heading containing "Preamble"
#        a quoted heading                             docs/design.md "What sets the speed"
#      A number n resolves to a heading "#... n" followed by "." or a space.
#   3. no tracked file names the directory beside the repository that holds the reference notes.
set -u
src=${1:-.}
cd "$src" || { echo "citations: cannot enter $src"; exit 1; }

if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files)
else
  mapfile -t files < <(find . -type f -not -path './.git/*' -not -path './build*' | sed 's|^\./||')
fi
declare -A tracked dirs
for f in "${files[@]}"; do
  tracked[$f]=1
  d=$f
  while [[ $d == */* ]]; do
    d=${d%/*}
    [[ -n ${dirs[$d]+x} ]] && break
    dirs[$d]=1
  done
done

failures=0
fail() { echo "$1"; failures=$((failures + 1)); }

# has_heading DOC KEY: KEY is a section number or a heading's text (case-insensitive).
has_heading() {
  local doc=$1 key=$2
  if [[ $key =~ ^[0-9]+(\.[0-9]+)*$ ]]; then
    grep -q -E "^#+ ${key//./\\.}[. ]" "$doc"
  else
    grep -i -F -- "$key" "$doc" | grep -q -E '^#+ '
  fi
}

num='[0-9]+(\.[0-9]+)*'
path_re='(^|[^A-Za-z0-9_./-])(([A-Za-z0-9_.-]+/)*[A-Za-z0-9_][A-Za-z0-9_.-]*\.md)([^A-Za-z0-9_].*)?$'

# check_tail WHERE DOC TAIL: the section numbers, "preamble" or quoted heading right after a
# citation of DOC.
check_tail() {
  local where=$1 doc=$2 t=$3 n q
  # (has_heading runs its own [[ =~ ]]: copy BASH_REMATCH before calling it.)
  if [[ $t =~ ^[,:]?\ *(section\ |sections\ |table\ |§)?\ *\"([^\"]+)\" ]]; then
    q=${BASH_REMATCH[2]}
    has_heading "$doc" "$q" || fail "$where: $doc has no heading \"$q\""
    return
  fi
  if [[ $t =~ ^\ +preamble ]]; then
    has_heading "$doc" preamble || fail "$where: $doc has no preamble heading"
    return
  fi
  [[ $t =~ ^,?\ +(section\ |sections\ |table\ |§)?($num) ]] || return
  n=${BASH_REMATCH[2]}
  t=${t:${#BASH_REMATCH[0]}}
  while :; do
    has_heading "$doc" "$n" || fail "$where: $doc has no section $n"
    [[ $t =~ ^(-|–|, | / | and | vs | to )($num) ]] || break
    n=${BASH_REMATCH[2]}
    t=${t:${#BASH_REMATCH[0]}}
  done
}

shared_re='\.\./'"shared"'|shared/(docs|seed)/'
while IFS= read -r hit; do
  fail "${hit:0:200}: refers to the reference notes outside the repository"
done < <(grep -I -n -E "$shared_re" -- "${files[@]}" 2> /dev/null)

# One pass over every line that names a .md file: FILE:LINE:TEXT.
while IFS= read -r hit; do
  f=${hit%%:*}
  hit=${hit#*:}
  line=${hit%%:*}
  rest=${hit#*:}
  fdir=.
  [[ $f == */* ]] && fdir=${f%/*}
  # Relative markdown links of a .md file: [text](theory.md#x), resolved beside the file.
  if [[ $f == *.md ]]; then
    links=$rest
    while [[ $links =~ \]\(([^\)\#\ ]+\.md)(\#[^\)]*)?\) ]]; do
      target=${BASH_REMATCH[1]}
      links=${links#*"${BASH_REMATCH[0]}"}
      [[ $target == *://* ]] && continue
      resolved=$(realpath -m --relative-to=. "$fdir/$target")
      [[ -n ${tracked[$resolved]+x} ]] || fail "$f:$line: link to $target: no such tracked file"
    done
  fi
  while [[ $rest =~ $path_re ]]; do
    p=${BASH_REMATCH[2]}
    tail=${BASH_REMATCH[4]}
    rest=$tail
    doc=""
    if [[ $p == */* ]]; then
      [[ -n ${dirs[${p%/*}]+x} ]] || continue  # an output path, not a document
      if [[ -n ${tracked[$p]+x} ]]; then
        doc=$p
      else
        fail "$f:$line: cites $p: no such tracked file"
        continue
      fi
    elif [[ $p == [A-Z]* && $p != FILE.md ]]; then  # FILE.md: a usage line's placeholder
      if [[ -n ${tracked[$fdir/$p]+x} ]]; then
        doc=$fdir/$p
      elif [[ -n ${tracked[$p]+x} ]]; then
        doc=$p
      else
        fail "$f:$line: cites $p: not beside $f nor at the top"
        continue
      fi
    else
      continue
    fi
    check_tail "$f:$line" "$doc" "$tail"
    if [[ $doc == docs/theory.md ]]; then
      open=$tail
      while [[ $open =~ open\ point\ ($num) ]]; do
        n=${BASH_REMATCH[1]}
        open=${open#*"${BASH_REMATCH[0]}"}
        has_heading "$doc" "$n" || fail "$f:$line: $doc has no section $n (open point)"
      done
    fi
  done
done < <(grep -I -n -F '.md' -- "${files[@]}" 2> /dev/null)

if ((failures > 0)); then
  echo "citations: $failures unresolved (tests/docs/citations.sh)"
  exit 1
fi
echo "citations: every cited document, section and heading exists (${#files[@]} files)"
