# Sourced by the *_over_nao_sim.sh tests. start_nao_sim ANV1 WORK START: starts `anv1 nao sim` on a free
# loopback port with the object at START, leaves its pid in $sim (the caller's EXIT trap kills it) and
# its tcp:// address in $url; fails the test if it does not report an address within 10 s.
start_nao_sim() {
  local anv1=$1 work=$2 start=$3
  "$anv1" nao sim --listen tcp://127.0.0.1:0 --start "$start" --time-scale 20 --duration 420 \
    >"$work/sim.json" 2>"$work/sim.err" &
  sim=$!
  for _ in $(seq 100); do
    grep -q listening "$work/sim.json" 2>/dev/null && break
    sleep 0.1
  done
  url=$(sed -n 's/.*"listening":"\([^"]*\)".*/\1/p' "$work/sim.json")
  [ -n "$url" ] || { echo "nao sim did not start: $(cat "$work/sim.err")"; exit 1; }
}
