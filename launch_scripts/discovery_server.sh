#!/usr/bin/env bash
# A Fast DDS discovery server bound to one address: runs fast-discovery-server with a SERVER
# profile whose only transport is UDPv4 whitelisted to --address (no builtin transports, no SHM),
# written to a temporary file that is removed when the server stops.
#
# usage: launch_scripts/discovery_server.sh --address IP [--port P] [--id N] [--profile-out FILE]
#   --address IP        the address clients reach the server at (an address of this host)
#   --port P            UDP port (default 11811)
#   --id N              server id 0..255 (default 0): GUID prefix 44.53.<N>.5f.45.50.52.4f.53.49.4d.41,
#                       position N in ROS_DISCOVERY_SERVER
#   --profile-out FILE  only write the XML profile (profile name hqp_discovery_server) and exit
# Stops on SIGINT/SIGTERM (forwarded to the server). See docs/deployment.md.
#
# Why not `fast-discovery-server -i 0 -l IP`: that server keeps the builtin transports, whose UDP
# has no interface whitelist, and Fast DDS 2.9 then rewrites every client address that belongs
# to this host into 127.0.0.1 (UDPTransportInterface::transform_remote_locator). Clients on the
# server's host whose UDP is whitelisted to IP listen on IP only (their sockets are bound to it),
# so the server's replies to 127.0.0.1 never reach them: they never match, while clients on other
# hosts do. With the whitelist below the server may not use loopback and sends to IP itself.
set -uo pipefail
address="" port=11811 id=0 profile_out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --address) address="$2"; shift 2 ;;
    --port) port="$2"; shift 2 ;;
    --id) id="$2"; shift 2 ;;
    --profile-out) profile_out="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "discovery_server: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$address" ] || { echo "discovery_server: --address IP is required" >&2; exit 2; }
[[ "$address" =~ ^[0-9]+\.[0-9]+\.[0-9]+\.[0-9]+$ ]] || { echo "discovery_server: --address must be an IPv4 address" >&2; exit 2; }
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -gt 0 ] && [ "$port" -lt 65536 ] || { echo "discovery_server: bad --port $port" >&2; exit 2; }
[[ "$id" =~ ^[0-9]+$ ]] && [ "$id" -le 255 ] || { echo "discovery_server: --id must be 0..255" >&2; exit 2; }
prefix="$(printf '44.53.%02x.5f.45.50.52.4f.53.49.4d.41' "$id")"

write_profile() {
  cat >"$1" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by launch_scripts/discovery_server.sh: discovery server $id on $address:$port. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hqp_discovery_server_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>$address</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="hqp_discovery_server">
      <rtps>
        <prefix>$prefix</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>hqp_discovery_server_udp</transport_id></userTransports>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>$address</address><port>$port</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
EOF
}

if [ -n "$profile_out" ]; then
  write_profile "$profile_out"
  exit $?
fi

command -v fast-discovery-server >/dev/null || { echo "discovery_server: fast-discovery-server not found (Debian fastdds-tools)" >&2; exit 1; }
xml="$(mktemp "${TMPDIR:-/tmp}/hqp_discovery_server.XXXXXX.xml")"
write_profile "$xml"
server=""
stop() { [ -n "$server" ] && kill -TERM "$server" 2>/dev/null; }
trap stop INT TERM
trap 'rm -f "$xml"' EXIT
echo "discovery_server: id $id, prefix $prefix, $address:$port (profile $xml)"
fast-discovery-server -x "hqp_discovery_server@$xml" &
server=$!
# wait returns early when a trapped signal arrives: wait again until the server has exited.
wait "$server"; rc=$?
while kill -0 "$server" 2>/dev/null; do wait "$server"; rc=$?; done
exit $rc
