#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# rasterctl's bash completion (client/rasterctl/rasterctl.bash), driven as
# bash drives it: COMP_WORDS and COMP_CWORD set, _rasterctl called,
# COMPREPLY read. What it offers is compared with what rasterctl itself
# says its words are (rasterctl --list-words KIND, printed from the tables
# its parser matches against): every kind of word list has a place where
# the completion offers exactly that list, a prefix narrows it to the
# words that start so, KEY=VALUE options complete their values whether
# bash splits the word at '=' or not, files are offered where a command
# takes one (only PNGs for image and snapshot), sockets after --socket,
# and the options offered are ones rasterctl takes.
# Usage: test_rasterctl_completion.sh RASTERCTL COMPLETION_FILE
set -u
rasterctl=$1
# shellcheck source=/dev/null
source "$2"
fails=0

ok() { echo "ok - $1"; }
not_ok() {
	echo "not ok - $1"
	fails=$((fails + 1))
}

# What the completion offers for the words "$@" (the last the one being
# completed), sorted, a line each. COMP_WORDS[0] is the rasterctl built.
offered() {
	COMP_WORDS=("$rasterctl" "$@")
	COMP_CWORD=$#
	COMPREPLY=()
	_rasterctl
	printf '%s\n' "${COMPREPLY[@]}" | sed '/^$/d' | LC_ALL=C sort
}

words() { "$rasterctl" --list-words "$1" | LC_ALL=C sort; }

# same NAME EXPECTED ACTUAL
same() {
	if [ "$2" = "$3" ]; then
		ok "$1"
	else
		not_ok "$1"
		diff <(echo "$2") <(echo "$3") | sed 's/^/# /'
	fi
}

# Where each list kind is offered: kind, then the words before the one completed.
contexts=(
	"aa|aa"
	"cap|stroke 2"
	"join|stroke 2 round"
	"fill-rule|fill-rule"
	"topology|mesh"
	"on-off|colorwrite"
	"depth-write|depth on less"
	"visibility|layer 0 0 10 10 1"
	"buffer|freebuffers"
	"stencil-op|stencil always 1 pass="
	"mask-op|mask use write"
	"accum|accum"
	"time|motion 8"
	"method|method"
	"blend|blend"
	"filter|texture-use 1"
	"wrap|texture-use 1 nearest"
	"align|text 0 0 hi align="
	"baseline|text 0 0 hi baseline="
	"direction|text 0 0 hi direction="
	"hinting|measure 0 0 hi hinting="
	"colors|color"
	"commands|"
)
declare -A covered
for c in "${contexts[@]}"; do
	kind=${c%%|*}
	read -r -a before <<<"${c#*|}"
	covered[$kind]=1
	want=$(words "$kind")
	if [[ ${before[*]: -1} == *= ]]; then
		# one word KEY=: the values come back as KEY=VALUE
		key=${before[-1]}
		unset 'before[-1]'
		got=$(offered "${before[@]}" "$key" | sed "s/^$key//")
	else
		got=$(offered "${before[@]}" "")
	fi
	[ -n "$want" ] || not_ok "rasterctl --list-words $kind says nothing"
	same "after '${c#*|}' the $kind list is offered whole" "$want" "$got"
done
# functions: depth's second word and the stencil's first are the same list and more
same "depth's second word: the functions and write, nowrite" \
	"$( (words func; words depth-write) | LC_ALL=C sort)" "$(offered depth on "")"
same "stencil's first word: off and the functions" \
	"$( (echo off; words func) | LC_ALL=C sort)" "$(offered stencil "")"
covered[func]=1

missing=""
for kind in $("$rasterctl" --list-words); do
	[ -n "${covered[$kind]:-}" ] || missing="$missing $kind"
done
if [ -z "$missing" ]; then ok "every kind rasterctl lists is offered somewhere"; else
	not_ok "kinds the completion test offers nowhere:$missing"; fi

same "a prefix narrows the list" "$(words aa | grep '^grid')" "$(offered aa grid)"
same "a colour prefix, case as typed" "$(words colors | grep '^dark')" "$(offered clear dark)"
same "KEY = VALUE split by bash: the values alone" "$(words align | grep '^c')" \
	"$(offered text 0 0 hi align = c)"
same "boundary= takes a colour" "$(words colors | grep '^rebecca' | sed 's/^/boundary=/')" \
	"$(offered flood 1,1 boundary=rebecca)"
same "a command's name as method's argument is the argument" "$(words commands | grep '^c')" \
	"$(offered method tessellate c)"
same "text's STRING that names a command is the string: its options follow" \
	"align=" "$(offered text 0 0 clear ali)"
same "a command follows a finished one" "$(words commands | grep '^re')" \
	"$(offered clear red re)"

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/sub"
touch "$dir/a.png" "$dir/b.txt" "$dir/c.sock"
same "image offers PNG files and directories" "$(printf '%s\n' "$dir/a.png" "$dir/sub")" \
	"$(offered image "$dir/")"
same "snapshot offers PNG files and directories" "$(printf '%s\n' "$dir/a.png" "$dir/sub")" \
	"$(offered snapshot "$dir/")"
same "run offers every file" "$(printf '%s\n' "$dir/a.png" "$dir/b.txt" "$dir/c.sock" "$dir/sub")" \
	"$(offered run "$dir/")"
same "texture's file" "$(printf '%s\n' "$dir/a.png" "$dir/sub")" "$(offered texture 1 "$dir/")"
same "font --data offers files" "$(printf '%s\n' "$dir/a.png" "$dir/b.txt" "$dir/c.sock" "$dir/sub")" \
	"$(offered font 1 --data "$dir/")"
same "--socket offers paths" "$dir/c.sock" "$(offered --socket "$dir/c")"

opts=$(offered -)
same "the options" "$(printf '%s\n' --help --list-words --socket --version)" "$opts"
for o in --help --version; do
	if "$rasterctl" "$o" >/dev/null 2>&1; then ok "rasterctl takes $o"; else
		not_ok "rasterctl refuses $o"; fi
done
if "$rasterctl" --socket "$dir/none" info >/dev/null 2>&1; [ $? -eq 1 ]; then
	ok "rasterctl takes --socket PATH (and fails to connect there)"
else
	not_ok "rasterctl --socket PATH"
fi

echo "# $fails failed"
[ "$fails" -eq 0 ]
