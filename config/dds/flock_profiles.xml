<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 profiles of the flock swarm. Participant profiles choose transport and discovery
  (select one with the dds-profile flag); data_writer/data_reader profiles hold each topic's QoS
  ("<topic>_writer", "<topic>_reader"). Deadlines are set in code from the control period
  (3 x period by default); everything else is here. Data sharing is off so that the transport
  chosen by the participant profile is the one that carries the data.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- healthy_check_timeout_ms: how long a writer waits on a shared-memory port whose reader
           may have died before it gives the port up. Fast DDS's default, 1000 ms, stalled every
           writer of a process that shared a port with a SIGKILLed one for a second (lab_tello_restart:
           every pose 1.0 s late, two vehicles landed on pose-lost); 250 ms stays inside
           pose_timeout_s + land_after_s (0.6 s). -->
      <transport_descriptor>
        <transport_id>shm</transport_id>
        <type>SHM</type>
        <healthy_check_timeout_ms>250</healthy_check_timeout_ms>
      </transport_descriptor>
      <!-- receiveBufferSize (every UDP transport): 1 MiB instead of the kernel's 208 KiB default (capped by net.core.rmem_max).
           With DDS-Security on a loaded host, a full socket buffer dropped authentication handshake
           messages (RcvbufErrors), and Fast DDS 2.9 does not recover a pair whose final handshake
           message was lost (docs/security.md). -->
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>120</maxInitialPeersRange>
        <receiveBufferSize>1048576</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_lan</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>udp_only</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <!-- One machine: shared memory for data, UDP on 127.0.0.1 only for discovery (unicast to the well-known ports of participant ids 0..maxInitialPeersRange-1). Nothing leaves the host. -->
    <participant profile_name="loopback" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>shm</transport_id><transport_id>udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <leaseDuration><sec>2</sec></leaseDuration>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <!-- One machine, Fast DDS processes only: shared memory for data AND discovery, no UDP socket at
         all. With `loopback` (SHM + UDP) Fast DDS 2.9 sends every sample to a local reader over both
         transports (the reader drops the second copy): measured with the UDP data ports blocked, a
         loopback swarm flew on, on shared memory alone. This profile sends each sample once, which
         cut an agent's CPU from 3.0 % to 2.0 % at 7 vehicles (docs/performance.md). Another vendor's
         DDS cannot join it (use `loopback` or `udp_only` for that), and every process of the swarm,
         flock-ctl and flock-view included, needs this same profile. -->
    <participant profile_name="shm">
      <rtps>
        <userTransports><transport_id>shm</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <leaseDuration><sec>2</sec></leaseDuration>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- A LAN with working multicast: SPDP multicast discovery on every interface; SHM between processes of one host, UDP between hosts. -->
    <participant profile_name="lan_multicast">
      <rtps>
        <userTransports><transport_id>shm</transport_id><transport_id>udp_lan</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- A LAN that drops multicast (many WiFi networks): list every host's address as an initial peer. Edit the addresses (use a copy of this file, passed with the dds-profiles-file flag). -->
    <participant profile_name="lan_unicast">
      <rtps>
        <userTransports><transport_id>shm</transport_id><transport_id>udp_lan</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        <initialPeersList>
          <locator><udpv4><address>192.168.1.11</address></udpv4></locator>
          <locator><udpv4><address>192.168.1.12</address></udpv4></locator>
          <locator><udpv4><address>192.168.1.13</address></udpv4></locator>
        </initialPeersList>
        </builtin>
      </rtps>
    </participant>
    <!-- One machine, many processes: shared memory for data, a Discovery Server on 127.0.0.1:11811 for discovery (`fastdds discovery -i 0 -l 127.0.0.1 -p 11811`). Simple discovery announces every participant to the 120 well-known ports of the loopback profile every 0.5 s and has every participant match every other's endpoints; a server sends each client only the endpoints it must match. Used by tests/bench/system_bench.py above 30 vehicles. -->
    <participant profile_name="loopback_discovery_client">
      <rtps>
        <userTransports><transport_id>shm</transport_id><transport_id>udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- Discovery Server client: start `fastdds discovery -i 0 -l ADDRESS -p 11811` on one host and put ADDRESS below (use a copy of this file, passed with the dds-profiles-file flag). -->
    <participant profile_name="discovery_client">
      <rtps>
        <userTransports><transport_id>shm</transport_id><transport_id>udp_lan</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- prefix of `fastdds discovery -i 0`; the locator is the server's address and port -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- UDP only, no shared memory, multicast discovery: for network-namespace tests, where SHM would carry data past a cut veth link. -->
    <participant profile_name="udp_only">
      <rtps>
        <userTransports><transport_id>udp_only</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- UDP only with a Discovery Server (multihost test; the test writes its own copy with the server address). -->
    <participant profile_name="udp_only_discovery_client">
      <rtps>
        <userTransports><transport_id>udp_only</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
          <discoveryProtocol>CLIENT</discoveryProtocol>
          <discoveryServersList>
            <!-- prefix of `fastdds discovery -i 0`; the locator is the server's address and port -->
            <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
              <metatrafficUnicastLocatorList>
                <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
              </metatrafficUnicastLocatorList>
            </RemoteServer>
          </discoveryServersList>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- MocapPose: mocap_bridge or sim -> agents, leader -->
    <data_writer profile_name="pose_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="pose_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- MocapPose on airframe_pose: the 10 Hz copies in the cells (spatial partitions), sim or
         mocap_bridge -> the agents and the leader of the 3 x 3 blocks around. The same QoS as pose;
         a topic of its own because Fast DDS compares the deadlines of every writer and reader of a
         topic, whatever their partitions (common/include/flock/common/dds/topics.hpp). -->
    <data_writer profile_name="airframe_pose_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="airframe_pose_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- UavState: agents, leader -> agents, monitor. Liveliness MANUAL_BY_TOPIC with a short lease:
         every state sample (one per control period) asserts it, so no separate liveliness traffic
         flows while a vehicle writes; it expires when the control loop stops writing, not only when
         the process dies. AUTOMATIC asserted every participant to every other one every 0.1 s
         (O(N^2) reliable WLP messages: 1.0 of 3.9 % CPU per agent at 7 vehicles, docs/performance.md).
         Readers request AUTOMATIC, which a MANUAL_BY_TOPIC writer satisfies, so foreign AUTOMATIC
         writers still match. -->
    <data_writer profile_name="state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- VelocityCommand: agent, leader -> sim or tello_bridge -->
    <data_writer profile_name="velocity_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="velocity_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- MissionCommand: operator -> everyone; reliable so no stop is lost, transient-local so a restarted node learns the current mission -->
    <data_writer profile_name="mission_command_writer">
      <!-- heartbeats every 50 ms so that a lost sample is repaired, and acknowledged, quickly -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>256</max_instances><max_samples_per_instance>4</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="mission_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>256</max_instances><max_samples_per_instance>4</max_samples_per_instance><allocated_samples>64</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- SwarmMetrics: monitor -> anyone -->
    <data_writer profile_name="metrics_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="metrics_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- VehicleStatus: tello_bridge, sim -> monitor -->
    <data_writer profile_name="vehicle_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="vehicle_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per vehicle id (1..254, 0 = all for missions): Fast DDS keeps 10 by default,
             and an 11th vehicle's samples were dropped -->
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>256</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>16</allocated_samples></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
