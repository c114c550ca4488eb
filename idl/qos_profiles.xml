<?xml version="1.0" encoding="UTF-8"?>
<!--
  qos_profiles.xml: the one Fast DDS (2.9) XML profiles file of twr-convoy.
  Loaded explicitly by twr::comm (env TWR_QOS_PROFILES, else the path compiled in);
  never picked up implicitly. Every endpoint is created from a named profile here;
  comm/ sets in code only what follows from run-time settings: deadline periods
  (from the world rate), the participant name, for "udp-interface" the interface
  address chosen by a flag, and data-sharing: every endpoint profile below leaves
  DataSharingQosPolicy at Fast DDS's default (AUTO), and comm/ turns it OFF on every
  endpoint unless the transport is "loopback" (data-sharing bypasses the transports,
  so that "shm" and "udp-loopback" are what carries the data when chosen).

  Participant profiles (pick one with twr::comm::Transport, i.e. the transport flag):
    twr-loopback       default: discovery over UDPv4 on 127.0.0.1 only (unicast
                       initial peers, no multicast), user data by data-sharing where
                       Fast DDS can use it (state, cmd: plain bounded types with
                       PREALLOCATED history), else over the SHM transport.
    twr-shm            SHM transport only: discovery and data; data-sharing off.
    twr-udp-loopback   UDPv4 on 127.0.0.1 only: discovery and data; data-sharing off.
    twr-udp-interface  UDPv4 on one named interface; comm/ builds the transport and
                       locators from the flag; data-sharing off. Leaves this host:
                       an explicit choice.

  Endpoint profiles (same name for the data_writer and the data_reader):
    state   twr/<id>/state   best-effort, keep-last 1, volatile
    cmd     twr/<id>/cmd     best-effort, keep-last 1, volatile
    status  twr/<id>/status  reliable, keep-last 1, transient-local
    roster  twr/roster       reliable, keep-last 1, transient-local
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
<profiles>

  <transport_descriptors>
    <!-- UDPv4 bound to loopback only. maxInitialPeersRange: how many participant ids
         (ports) per domain the initial peer 127.0.0.1 is expanded to. Fast DDS's
         default of 4 was measured to leave participants 5+ undiscovered; a convoy
         of N robots has N+3 participants. Raise this (up to ~120, a domain's port
         map) for bigger convoys; each id costs one discovery datagram per announce. -->
    <transport_descriptor>
      <transport_id>twr_udp_lo</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
    <!-- Shared memory: 512 KiB segment per participant, enough for keep-last 1
         of every twr type (largest: Roster, ~3 KiB). -->
    <transport_descriptor>
      <transport_id>twr_shm</transport_id>
      <type>SHM</type>
      <segment_size>524288</segment_size>
      <port_queue_capacity>512</port_queue_capacity>
    </transport_descriptor>
  </transport_descriptors>

  <!-- Default: loopback only. Discovery (metatraffic) goes over UDPv4 127.0.0.1 with
       unicast initial peers; no builtin multicast. SHM carries user data.
       Fast DDS 2.9 sends a sample once per transport that can reach a reader's
       announced locators, so SHM + UDP side by side sent every sample twice
       (docs/design.md "Fast DDS behaviour the design relies on"; measured again:
       2000 cmd samples cost 2000 extra UDP datagrams). XML cannot name an SHM locator (it carries a host id only the SHM
       transport knows), so comm/ sets this profile's user-data (default unicast)
       locator list to the SHM transport's own locator in code; UDP then carries
       discovery alone (checked by tests/comm: peers announce SHM user locators only). -->
  <participant profile_name="twr-loopback" is_default_profile="true">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>twr_shm</transport_id>
        <transport_id>twr_udp_lo</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <avoid_builtin_multicast>true</avoid_builtin_multicast>
        <!-- a unicast metatraffic list and no multicast list: no multicast at all -->
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <!-- Shared memory only (discovery included: SHM emulates multicast on this host). -->
  <participant profile_name="twr-shm">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>twr_shm</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>

  <!-- UDPv4 on 127.0.0.1 only, for discovery and data. -->
  <participant profile_name="twr-udp-loopback">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>twr_udp_lo</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <avoid_builtin_multicast>true</avoid_builtin_multicast>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      <defaultUnicastLocatorList>
        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
      </defaultUnicastLocatorList>
    </rtps>
  </participant>

  <!-- UDPv4 on one named interface. The transport (whitelist = that interface's
       address), the locators and the initial peers are filled in by comm/ at run
       time from the interface flag; only the discovery timing lives here. -->
  <participant profile_name="twr-udp-interface">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <avoid_builtin_multicast>true</avoid_builtin_multicast>
      </builtin>
    </rtps>
  </participant>

  <!-- state: the world's per-step output. Best-effort, keep-last 1: a late state is
       worth nothing once the next exists; lockstep re-sends state k until answered.
       PREALLOCATED history + a plain, bounded type lets data-sharing (AUTO) deliver
       it between processes of this host on the loopback transport (comm/ sets it OFF
       on the others). Deadline is set in code (~3 world periods). -->
  <data_writer profile_name="state">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="state">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_reader>

  <!-- cmd: best-effort, keep-last 1 (not reliable). Only the newest command may
       drive a robot: a reliable repair of a lost command arrives late and would
       be superseded anyway in real time (and the world's command timeout brakes a
       robot whose commands stop). In lockstep a lost command is repaired by the
       protocol, not by DDS: the world re-sends state k until every answer for k
       is in, and the robot answers the re-sent state again (duplicates ignored).
       Reliable would add a heartbeat/ACKNACK exchange per robot per step to the
       hottest path for nothing. Deadline is set in code. -->
  <data_writer profile_name="cmd">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="cmd">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>BEST_EFFORT</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
    <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
  </data_reader>

  <!-- status: reliable, keep-last 1, transient-local: a monitor or launcher that
       starts late still gets each follower's latest status. Heartbeat 100 ms
       (default 3 s) so a lost sample is repaired within ~0.1 s. -->
  <data_writer profile_name="status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability>
        <kind>RELIABLE</kind>
        <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
      </reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
    </times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="status">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

  <!-- roster: reliable, transient-local; only the latest roster (epoch) matters, so
       keep-last 1. Every process joining late gets it. Heartbeat 100 ms. -->
  <data_writer profile_name="roster">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability>
        <kind>RELIABLE</kind>
        <max_blocking_time><sec>0</sec><nanosec>100000000</nanosec></max_blocking_time>
      </reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
      <publishMode><kind>SYNCHRONOUS</kind></publishMode>
    </qos>
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
    </times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_writer>
  <data_reader profile_name="roster">
    <topic>
      <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>TRANSIENT_LOCAL</kind></durability>
    </qos>
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
    </times>
    <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
  </data_reader>

</profiles>
</dds>
