# SPDX-License-Identifier: MIT
# bash completion for rasterctl: options, commands, the words a command's
# argument may be (aa modes, blend operators, colours, ...), files and
# sockets. The word lists are rasterctl's own, asked of the rasterctl
# being completed (rasterctl --list-words KIND), so they are the lists its
# parser matches against.

# The words of KIND, a line each, from the rasterctl in COMP_WORDS[0].
_rasterctl_list()
{
	"${COMP_WORDS[0]}" --list-words "$1" 2>/dev/null
}

# Add the words of stdin (a line each) that start with $1 to COMPREPLY.
# Fed by a redirection, never a pipe, so that it runs in this shell.
_rasterctl_add()
{
	local cur=$1 w
	while IFS= read -r w; do
		[[ $w == "$cur"* ]] && COMPREPLY+=("$w")
	done
}

# Add the files (and directories) that start with $1; $2: a glob the
# files must match, e.g. *.png.
_rasterctl_files()
{
	local cur=$1 glob=${2:-} f
	compopt -o filenames 2>/dev/null
	while IFS= read -r f; do
		# shellcheck disable=SC2053 # $glob is a pattern, matched as one
		if [[ -d $f || -z $glob || $f == $glob ]]; then
			COMPREPLY+=("$f")
		fi
	done < <(compgen -f -- "$cur")
}

# The values of a KEY=VALUE option of text, measure, stencil and flood.
_rasterctl_values()
{
	case $1 in
	align | baseline | direction | hinting) _rasterctl_list "$1" ;;
	fail | pass) _rasterctl_list stencil-op ;;
	boundary) _rasterctl_list colors ;;
	esac
}

# The words that may stand at argument ARG (1 = the first after the
# command) of command CMD, whose arguments so far are in WORDS: a kind of
# rasterctl's lists, or literal words, or "files[:GLOB]". Prints them as
# "list KIND", "word W" or "files GLOB" lines; nothing: no suggestion.
_rasterctl_slots()
{
	local cmd=$1 arg=$2 prev=$3
	case $cmd:$arg in
	aa:1) echo "list aa" ;;
	stroke:2) echo "list cap" ;;
	stroke:3) echo "list join" ;;
	fill-rule:1) echo "list fill-rule" ;;
	clip:1) echo "word reset" ;;
	color:1 | clear:1 | triangle:3 | triangle:6 | triangle:9) echo "list colors" ;;
	depth:1 | colorwrite:1) echo "list on-off" ;;
	depth:2) echo "list func"; echo "list depth-write" ;;
	depth:3) echo "list depth-write" ;;
	freebuffers:*) echo "list buffer" ;;
	method:1) echo "list method" ;;
	mesh:1) echo "list topology" ;;
	blend:1) echo "list blend" ;;
	accum:1) echo "list accum" ;;
	motion:2) echo "list time" ;;
	layer:6) echo "list visibility" ;;
	stencil:1) echo "word off"; echo "list func" ;;
	mask:1) printf 'word %s\n' off use write ;;
	mask:*) [[ $prev == write ]] && echo "list mask-op" || echo "word write" ;;
	texture-use:1) echo "word none" ;;
	texture-use:2) echo "list filter" ;;
	texture-use:3 | texture-use:4) echo "list wrap" ;;
	image:1 | texture:2 | snapshot:1) echo "files *.png" ;;
	image:*) [[ $prev == --filter ]] && echo "list filter" || echo "word --filter" ;;
	run:1) echo "files" ;;
	font:2) echo "files"; printf 'word %s\n' --match --data ;;
	font:3) [[ $prev == --data ]] && echo "files" ;;
	text:* | measure:*)
		((arg > 3)) && printf 'word %s\n' size= align= baseline= direction= rotate= \
			font= fallback= hinting= language= ;;
	esac
}

_rasterctl()
{
	local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]}
	local i w cmd="" at=0 key kind slot commands only=""
	COMPREPLY=()

	# KEY=VALUE: one word, or three ("KEY" "=" "VALUE") when
	# COMP_WORDBREAKS splits at '=', as it does by default
	if [[ $cur == *=* ]]; then
		key=${cur%%=*}
		while IFS= read -r w; do
			[[ $key=$w == "$cur"* ]] && COMPREPLY+=("$key=$w")
		done < <(_rasterctl_values "$key")
		return 0
	fi
	if [[ $prev == = && $COMP_CWORD -ge 2 ]]; then
		_rasterctl_add "$cur" < <(_rasterctl_values "${COMP_WORDS[COMP_CWORD - 2]}")
		return 0
	fi

	# the options before the first command
	case $prev in
	--socket)
		_rasterctl_files "$cur"
		return 0
		;;
	--list-words)
		_rasterctl_add "$cur" < <(_rasterctl_list "")
		return 0
		;;
	esac

	commands=$'\n'$(_rasterctl_list commands)$'\n'
	for ((i = COMP_CWORD - 1; i >= 1; i--)); do
		if [[ $commands == *$'\n'"${COMP_WORDS[i]}"$'\n'* ]]; then
			cmd=${COMP_WORDS[i]}
			at=$i
			break
		fi
	done
	# a command's name that is an argument whatever it says, as rasterctl
	# reads it: the first of method, freebuffers, accum and image, text's
	# STRING, font's PATH (or PATTERN, FILE)
	if ((at >= 2)); then
		case ${COMP_WORDS[at - 1]} in
		method | freebuffers | accum | image) ((at -= 1)) ;;
		--match | --data) [[ ${COMP_WORDS[at - 3]:-} == font ]] && ((at -= 3)) ;;
		*)
			if [[ ${COMP_WORDS[at - 2]} == font ]]; then
				((at -= 2))
			elif ((at >= 4)) && [[ ${COMP_WORDS[at - 3]} == text || ${COMP_WORDS[at - 3]} == measure ]]; then
				((at -= 3))
			fi
			;;
		esac
		cmd=${COMP_WORDS[at]}
	fi
	if [[ -z $cmd && $cur == -* ]]; then
		_rasterctl_add "$cur" < <(printf '%s\n' --socket --help --version --list-words)
		return 0
	fi
	if [[ -n $cmd ]]; then
		while read -r kind slot; do
			case $kind in
			list) _rasterctl_add "$cur" < <(_rasterctl_list "$slot") ;;
			word) [[ $slot == "$cur"* ]] && COMPREPLY+=("$slot") ;;
			files)
				_rasterctl_files "$cur" "$slot"
				only=1
				;;
			esac
		done < <(_rasterctl_slots "$cmd" $((COMP_CWORD - at)) "$prev")
		# a file, or text's string and options, may be any word: no command there
		[[ -n $only || $cmd == text || $cmd == measure || $cmd == font ]] && return 0
		((${#COMPREPLY[@]})) && return 0
	fi
	# another command may start here
	_rasterctl_add "$cur" < <(_rasterctl_list commands)
	return 0
}

complete -F _rasterctl rasterctl
