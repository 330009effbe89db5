<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one DDS profile file of hqp-dds. Every process loads it through hqp_dds_common
  (hqp::dds::Participant). The file is chosen by the flag dds-profiles or HQP_DDS_PROFILES_FILE,
  the participant profile by the flag dds-profile or HQP_DDS_PROFILE. See docs/dds.md.

  Network rule of this machine: no participant started in the root namespace may send to a
  non-loopback address. So no builtin transports (they multicast out of every interface): only
  UDPv4 restricted to 127.0.0.1 and shared memory. hqp_dds_common refuses a profile that enables
  the builtin transports or a UDP/TCP transport without an interface whitelist.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hqp_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hqp_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: one host, one transport for every sample: UDP on 127.0.0.1.
         Not SHM + UDP: Fast DDS 2.9.1 keeps both kinds of locators that a local peer announces
         and sends every sample over both (perf: SharedMemTransport::send and sendto per write;
         1 kHz of states gave 1000 UDP datagrams/s next to the SHM copies), so every reader was
         woken twice per sample and the 48 KB collision blocks were copied twice. UDP alone was
         the faster of the two single transports for the graph (docs/deployment.md, "Latency
         benchmark"); hqp_shm_only remains for a host without sockets. -->
    <participant profile_name="hqp_local" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hqp_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- 2.9.1 sometimes misses the first discovery reply; re-announcing every 0.5 s
                 bounds a late match to ~0.6 s (shared/notes). -->
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <!-- A participant silent this long is removed (matched counts drop). Dead peers are
                 detected earlier by the writers' liveliness and deadline QoS. -->
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- UDP on 127.0.0.1 only (no SHM): every sample is visible to `tshark -i lo`. -->
    <participant profile_name="hqp_udp_loopback">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hqp_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Shared memory only: no socket traffic at all between processes of one host. -->
    <participant profile_name="hqp_shm_only">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hqp_shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
