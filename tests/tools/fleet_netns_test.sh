#!/usr/bin/env bash
# A fleet across machines: three network namespaces (each with its own network stack, as three
# hosts would have), joined by veth pairs to a bridge, with a multicast route in each. Every
# vehicle's simulator, flight computer and bridge run in three different namespaces, so every
# step of every lockstep crosses the bridge as LCM multicast (TTL 1), never loopback. The fleet
# must complete as on one machine. Set up and torn down here, as root (exit 77 otherwise).
#   fleet_netns_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src="$1" work="$2"
# The fleet's ten ports, leased on this machine (tools/lcm-lease).
[[ $# -ge 3 ]] || exec "$src/tools/lcm-lease" --count 10 -- bash "$0" "$src" "$work" {url}
first_port=$(sed -n 's/.*:\([0-9]*\)?.*/\1/p' <<<"$3")
fail() { echo "FAILED: $*" >&2; exit 1; }
[[ $(id -u) -eq 0 ]] || { echo "skipped: network namespaces need root"; exit 77; }
command -v ip >/dev/null || fail "ip not installed (iproute2)"
rm -rf "$work" && mkdir -p "$work"
tag=$((RANDOM % 900 + 100))  # names of our own: tests may run beside others
bridge="atbr$tag" subnet="10.$((tag % 200 + 20)).77"
names=("atA$tag" "atB$tag" "atC$tag")
teardown() {
  for i in 0 1 2; do ip netns del "${names[$i]}" 2>/dev/null || true; done
  ip link del "$bridge" 2>/dev/null || true
}
trap teardown EXIT
ip link add "$bridge" type bridge
# Without IGMP snooping the bridge floods multicast to every port, as a plain switch does.
echo 0 >"/sys/class/net/$bridge/bridge/multicast_snooping"
ip addr add "$subnet.1/24" dev "$bridge"
ip link set "$bridge" up
for i in 0 1 2; do
  ns=${names[$i]}
  ip netns add "$ns"
  ip link add "vh$i$tag" type veth peer name "vn$i$tag"
  ip link set "vn$i$tag" netns "$ns"
  ip link set "vh$i$tag" master "$bridge" up
  ip netns exec "$ns" ip link set lo up
  ip netns exec "$ns" ip addr add "$subnet.$((i + 10))/24" dev "vn$i$tag"
  ip netns exec "$ns" ip link set "vn$i$tag" up
  ip netns exec "$ns" ip route add 224.0.0.0/4 dev "vn$i$tag"
done
# A multicast datagram from one namespace reaches another over the bridge, and only over it:
# with the receiver's veth down it does not arrive.
probe() {  # SENDER_NS RECEIVER_NS: 0 when a datagram to the LCM group arrives
  local port=$((7800 + RANDOM % 100))
  ip netns exec "$2" python3 -c "
import socket, struct, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(('', $port))
s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, struct.pack('4s4s', socket.inet_aton('239.255.76.67'), socket.inet_aton('0.0.0.0')))
s.settimeout(2)
try:
    s.recv(64); sys.exit(0)
except socket.timeout:
    sys.exit(1)" &
  local rx=$!
  sleep 0.5
  ip netns exec "$1" python3 -c "
import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
for _ in range(5): s.sendto(b'airtube', ('239.255.76.67', $port))"
  wait "$rx"
}
probe "${names[0]}" "${names[1]}" || fail "multicast does not cross the bridge"
ip netns exec "${names[1]}" ip link set "vn1$tag" down
if probe "${names[0]}" "${names[1]}"; then fail "multicast arrived without the bridge: not isolated"; fi
ip netns exec "${names[1]}" ip link set "vn1$tag" up
ip netns exec "${names[1]}" ip route add 224.0.0.0/4 dev "vn1$tag" 2>/dev/null || true
probe "${names[0]}" "${names[1]}" || fail "multicast does not cross the bridge after the link came back"
echo "netns: ${names[*]} on bridge $bridge ($subnet.0/24), multicast routed to the veths"

url="${3/ttl=0/ttl=1}"  # TTL 1: leaves the namespace, stays on the segment
"$src/tools/fleet" run "$src/tools/fleets/bay_crossing.toml" \
  --netns "$(IFS=,; echo "${names[*]}")" --lcm-url "$url" --out "$work/fleet" 2>&1 |
  tee "$work/fleet.out" || fail "the fleet across namespaces failed"
python3 - "$work/fleet" "$first_port" "${names[@]}" <<'PY' || fail "the fleet report"
import json, sys
folder, first_port, names = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
r = json.load(open(f"{folder}/fleet.json"))
assert r["passed"], r
assert len(r["vehicles"]) == 10 and all(v["completed"] for v in r["vehicles"]), r["vehicles"]
sep = r["separation"]
assert sep["flown_min_distance"]["distance_m"] > sep["margin_m"], sep
assert all(v["log_missing_steps"] == 0 for v in r["vehicles"]), r["vehicles"]
assert r["run"]["netns"] == names, r["run"]
# Each vehicle on its own port of the one group (the URL's port + its index): a process reads
# its own vehicle's traffic only.
ports = [int(u.split(":")[2].split("?")[0]) for u in r["run"]["vehicle_lcm_urls"].values()]
assert ports == list(range(first_port, first_port + 10)), r["run"]["vehicle_lcm_urls"]
print(f"across namespaces: 10 vehicles completed, closest {r['separation']['flown_min_distance']['distance_m']:.1f} m, "
      f"fleet log {r['run']['fleet_log_events']} events")
PY
# The one fleet log holds every vehicle's record: a vehicle's report made from it (its prefix
# and key) is the report made from its own record, in every field but the wall clock.
read -r v3_route east north < <(python3 -c "
import json; p = json.load(open('$work/fleet/plan.json'))
print([v['route_file'] for v in p['vehicles'] if v['id'] == 'V3'][0], p['wind']['wind_east_mps'], p['wind']['wind_north_mps'])")
"$src/build/tools/airtube-report" "$work/fleet/fleet.lcmlog" --prefix FLEET_V3_ --route "$v3_route" \
  --key-file "$work/fleet/V3/link.key" --forecast-wind-east "$east" --forecast-wind-north "$north" --no-plots \
  --out "$work/v3-from-fleet-log" >"$work/v3.out" 2>&1 || fail "report from the fleet log: $(cat "$work/v3.out")"
"$src/tools/compare-reports" "$work/fleet/V3" "$work/v3-from-fleet-log" ||
  fail "V3's report from the fleet log differs from its own"
echo "fleet across namespaces: ok"
