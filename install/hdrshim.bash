# bash completion for hdrshim (installed as share/bash-completion/completions/hdrshim): the
# launcher's options, read from its own --help, then the program's name, then the program's
# own completion (bash-completion's _command_offset) or file names.
_hdrshim() {
  local cur=${COMP_WORDS[COMP_CWORD]} line long kind i program=0
  local -a options=()
  local -A takes_value=()
  # --help's option lines: "  --zones ZONES   ...", "  -h,--help   ...", "  --off   0: ..."
  while read -r long kind _; do
    long=${long##*,}
    [[ $long == --* ]] || continue
    options+=("$long")
    [[ $kind =~ ^[A-Z]+ ]] && takes_value[$long]=1
  done < <("${COMP_WORDS[0]}" --help 2>/dev/null | grep -E '^ +-')
  # The program is the first word that is neither an option nor an option's value.
  for ((i = 1; i < COMP_CWORD; i++)); do
    case ${COMP_WORDS[i]} in
      --) program=$((i + 1)); break ;;
      -*) [[ -n ${takes_value[${COMP_WORDS[i]}]-} ]] && ((i++)) ;;
      *) program=$i; break ;;
    esac
  done
  if ((program > 0 && program < COMP_CWORD)); then
    if declare -F _command_offset >/dev/null; then
      _command_offset "$program"
    else
      mapfile -t COMPREPLY < <(compgen -f -- "$cur")
    fi
  elif ((program == 0 && COMP_CWORD > 1)) &&
    [[ -n ${takes_value[${COMP_WORDS[COMP_CWORD - 1]}]-} ]]; then
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")  # an option's value
  elif [[ $cur == -* && program -eq 0 ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${options[*]}" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -c -- "$cur")
  fi
}
complete -F _hdrshim hdrshim
