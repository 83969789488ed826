<?xml version="1.0" encoding="UTF-8" ?>
<!--
  rendezvous QoS profiles for Fast DDS 2.9 (Debian 12). Loaded by rendezvous::dds::Participant
  from $RENDEZVOUS_QOS_FILE, else <prefix>/share/rendezvous/qos/rendezvous_qos.xml, else the
  source tree.

  - Participant "rendezvous_localhost": the default participant profile. Localhost only:
    shared memory plus UDPv4 whitelisted to 127.0.0.1, no builtin transports, discovery by
    unicast to 127.0.0.1 (no multicast). The wrapper refuses a profile that breaks any of this.
    "rendezvous_localhost_radio" (small messages) and "rendezvous_localhost_udp" (no shared
    memory, for counted participants) follow the same rules.
  - data_writer / data_reader profiles are named after topics (as rmw_fastrtps does); a topic
    without its own profile gets "rendezvous_default_writer" / "rendezvous_default_reader".
  - Fast DDS 2.9 XML does not know <history> inside <qos>: history and resource limits go in
    <topic><historyQos> / <resourceLimitsQos>.
  - Every participant profile allocates its discovery histories as announcements come
    (<builtin> reader/writerHistoryMemoryPolicy DYNAMIC_REUSABLE) and keeps room for two
    unicast locators per remote entity (<allocation><remote_locators>: SHM and UDPv4 on
    127.0.0.1), not the default four. Participant, reader and writer counts stay unlimited
    (a 49-robot team has 49 radios on its team domain).
  - Every data_writer / data_reader profile sets historyMemoryPolicy DYNAMIC_REUSABLE: Fast
    DDS 2.9's default (PREALLOCATED_WITH_REALLOC) reserves allocated_samples (100) caches of the
    type's largest serialized size per history up front, which for the unbounded sequences of
    our IDL types is most of a radio's heap. Measured (16-robot distributed-mapper team, DGS):
    a radio process 60 MB -> 28 MB resident, the result bit-identical.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>rendezvous_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>rendezvous_udp_localhost</transport_id>
        <type>UDPv4</type>
        <!-- Sockets are opened on loopback only; nothing is sent on any other interface. -->
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Initial peers without a port expand to the well-known ports of participant ids
             0..N-1 on 127.0.0.1; two participants whose ids are both >= N never discover each
             other (measured: 34 processes on one domain with N = 32 left one reader unmatched;
             49 with N = 100 all matched). 100 keeps every port below 65536 for domains <= 130. -->
        <maxInitialPeersRange>100</maxInitialPeersRange>
      </transport_descriptor>
      <!-- The radio's team-domain participant: RTPS messages of at most 1400 bytes, so that
           large samples are fragmented and every piece fits a small flow-controller budget. -->
      <transport_descriptor>
        <transport_id>rendezvous_shm_radio</transport_id>
        <type>SHM</type>
        <maxMessageSize>1400</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>rendezvous_udp_radio</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>1400</maxMessageSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>100</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="rendezvous_localhost">
      <rtps>
        <name>rendezvous</name>
        <!-- Remote entities announce at most two unicast locators here (shared memory and
             UDPv4 on 127.0.0.1), not Fast DDS's default room for four. -->
        <allocation>
          <remote_locators>
            <max_unicast_locators>2</max_unicast_locators>
            <max_multicast_locators>1</max_multicast_locators>
          </remote_locators>
        </allocation>
        <builtin>
          <!-- Discovery histories (PDP/EDP) allocate each announcement as it comes instead of
               preallocating caches of the default payload size. -->
          <readerHistoryMemoryPolicy>DYNAMIC_REUSABLE</readerHistoryMemoryPolicy>
          <writerHistoryMemoryPolicy>DYNAMIC_REUSABLE</writerHistoryMemoryPolicy>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
          <!-- Setting a unicast list (and no multicast list) turns off the default discovery
               multicast group 239.255.0.1. No port: Fast DDS uses the domain's well-known port. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>rendezvous_shm</transport_id>
          <transport_id>rendezvous_udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Same localhost-only rules, for the radio's team-domain participant (small messages). -->
    <participant profile_name="rendezvous_localhost_radio">
      <rtps>
        <name>rendezvous_radio</name>
        <!-- Remote entities announce at most two unicast locators here (shared memory and
             UDPv4 on 127.0.0.1), not Fast DDS's default room for four. -->
        <allocation>
          <remote_locators>
            <max_unicast_locators>2</max_unicast_locators>
            <max_multicast_locators>1</max_multicast_locators>
          </remote_locators>
        </allocation>
        <builtin>
          <!-- Discovery histories (PDP/EDP) allocate each announcement as it comes instead of
               preallocating caches of the default payload size. -->
          <readerHistoryMemoryPolicy>DYNAMIC_REUSABLE</readerHistoryMemoryPolicy>
          <writerHistoryMemoryPolicy>DYNAMIC_REUSABLE</writerHistoryMemoryPolicy>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
          <!-- Setting a unicast list (and no multicast list) turns off the default discovery
               multicast group 239.255.0.1. No port: Fast DDS uses the domain's well-known port. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <!-- Shared memory stays. Tried UDPv4 alone here (it saves a radio the SHM segments
             of its peers it maps: 77 /dev/shm mappings, 4.2 MB of shared dirty pages per
             radio at 49 robots): a 16-robot grid team then took 54.5 s against 7.7 s with
             this file before (one run each, load 3-23, so not a controlled comparison), and
             at 49 robots the team domain's sockets overflowed (UDP RcvbufErrors: 283,000 in
             the first 60 s, with 4 MB receive buffers too) while discovery announcements
             queued up in them. -->
        <userTransports>
          <transport_id>rendezvous_shm_radio</transport_id>
          <transport_id>rendezvous_udp_radio</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Same localhost-only rules over UDPv4 alone (no shared memory), for participants whose
         datagrams are counted (ParticipantOptions::count_wire_bytes: the mission radio's
         team-domain participant, which carries all inter-robot traffic). -->
    <participant profile_name="rendezvous_localhost_udp">
      <rtps>
        <name>rendezvous_udp</name>
        <!-- Remote entities announce at most two unicast locators here (shared memory and
             UDPv4 on 127.0.0.1), not Fast DDS's default room for four. -->
        <allocation>
          <remote_locators>
            <max_unicast_locators>2</max_unicast_locators>
            <max_multicast_locators>1</max_multicast_locators>
          </remote_locators>
        </allocation>
        <builtin>
          <!-- Discovery histories (PDP/EDP) allocate each announcement as it comes instead of
               preallocating caches of the default payload size. -->
          <readerHistoryMemoryPolicy>DYNAMIC_REUSABLE</readerHistoryMemoryPolicy>
          <writerHistoryMemoryPolicy>DYNAMIC_REUSABLE</writerHistoryMemoryPolicy>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>rendezvous_udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Fallbacks for topics without a profile of their own. -->
    <data_writer profile_name="rendezvous_default_writer">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rendezvous_default_reader">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Distributed Gauss-Seidel: every separator message matters (a lost one stalls the
         neighbour's iteration), and the key is only the sender, so one instance carries the
         messages to all its neighbours: keep all, reliable. -->
    <data_writer profile_name="rt/rendezvous/dgs_iterate">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <!-- Unacknowledged samples a writer may hold (Fast DDS requires
             max_samples >= max_instances * max_samples_per_instance). -->
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/dgs_iterate">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <!-- Untaken samples: up to 500 from each of 64 robots. -->
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Round statuses of the Distributed Gauss-Seidel team: one per robot and round, every
         one needed for the round barrier; same as the iterates. -->
    <data_writer profile_name="rt/rendezvous/dgs_status">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <!-- Unacknowledged samples a writer may hold (Fast DDS requires
             max_samples >= max_instances * max_samples_per_instance). -->
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/dgs_status">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <!-- Untaken samples: up to 500 from each of 64 robots. -->
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Keyframes: a late reader (a robot met later) gets each robot's recent keyframes. -->
    <data_writer profile_name="rt/rendezvous/keyframes">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/keyframes">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- The front-end's streams inside one robot (sim_frontend -> object_mapper): every
         detection and every cloud is needed (the mapper completes keyframe k only once its
         Keyframe_, PointCloud_ and num_detections ObjectDetection_s are in), and a mapper that
         lags behind receives keyframes in bursts. Reliable, keep all, volatile (a keep-all
         writer drops a sample from its history as soon as every reader acknowledged it, so
         only unacknowledged samples count against the limits; inside one process delivery is
         synchronous). A full history blocks the writer up to max_blocking_time, then Write()
         returns false. Samples larger than the generated type's nominal maximum (fastddsgen
         2.3 sizes unbounded sequences at 100 elements) are delivered: the history reallocates
         payloads (PREALLOCATED_WITH_REALLOC, the DataWriter default); test/sim_frontend_test. -->
    <data_writer profile_name="rt/rendezvous/detections">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/detections">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Discovered objects (object_discovery): class-agnostic ObjectDetection_s, one per
         segment of a cloud; the same QoS as rt/rendezvous/detections. -->
    <data_writer profile_name="rt/rendezvous/discovered_objects">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/discovered_objects">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>20000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>5000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Point clouds: one per keyframe, up to width x height points (64 x 48 = 3072 points,
         37 kB). 1000 unacknowledged clouds per robot (at most 37 MB, allocated on demand) is
         more than a whole mission of a mapper in another process that stopped reading. -->
    <data_writer profile_name="rt/rendezvous/point_cloud">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/point_cloud">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4000</max_samples>
          <max_instances>4</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>

    <!-- Camera info: the front-end publishes its camera once; the mapper may start later and
         must still get it. Latest per robot, reliable, transient local. -->
    <data_writer profile_name="rt/rendezvous/camera_info">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/camera_info">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <!--
      The radio: the inter-robot link is a shared, slow channel. Writers of what crosses it
      publish asynchronously through a byte-limited flow controller, set up from C++ (below).

      Fast DDS 2.9.1 XML has no <flow_controller_descriptor_list> and no <flow_controller_name>
      (that syntax arrived in 2.14.2 / 2.6.9 / 3.0): 2.9 rejects the whole file for the first
      and silently ignores the second. 2.9's XML way
      is the legacy <throughputController> of a data_writer with an ASYNCHRONOUS publishMode.
      Fast DDS 2.9 registers every such legacy controller under the participant's GUID, so all
      writers in one participant that use one share ONE budget, sized by the first writer
      created: exactly one radio per robot process. Keep the numbers equal in every profile.
      Named per-writer controllers are available from C++: ParticipantOptions::flow_controllers
      and WriterOptions::flow_controller (see interfaces/dds/include/rendezvous/dds/participant.h).

      Newer Fast DDS syntax, for when Debian ships it:
        <participant profile_name="rendezvous_localhost"><rtps>
          <flow_controller_descriptor_list>
            <flow_controller_descriptor>
              <name>radio</name>
              <scheduler>FIFO</scheduler>
              <max_bytes_per_period>12500</max_bytes_per_period>
              <period_ms>100</period_ms>
            </flow_controller_descriptor>
          </flow_controller_descriptor_list>
        </rtps></participant>
        <data_writer profile_name="...">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy><qos><publishMode>
          <kind>ASYNCHRONOUS</kind>
          <flow_controller_name>radio</flow_controller_name>
        </publishMode></qos></data_writer>
    -->

    <!-- Condensed measurements cross the radio (Lazaro et al.): keyed by (sender, addressee);
         a condensed graph larger than one Ethernet frame is several samples of one version,
         so each instance keeps the last 64 (one graph of up to 64 parts, 320 factors). The
         team domain holds one instance per ordered pair of robots: up to 4096 (64 robots),
         far above Fast DDS's default of 10 instances, which loses whole pairs' samples in a
         team of four. -->
    <data_writer profile_name="rt/rendezvous/condensed_graph">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>4096</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/condensed_graph">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>4096</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <data_writer profile_name="rt/rendezvous/matched_nodes">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>4096</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/matched_nodes">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>4096</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>

    <data_writer profile_name="rt/rendezvous/object_map">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/object_map">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Point-cloud chunks (the point-cloud baseline, cloud_exchange): every chunk of a
         transfer is needed, the sender paces them (about one clock step of chunks unacknowledged
         per link), one instance per sending robot: keep all, reliable, volatile. -->
    <data_writer profile_name="rt/rendezvous/cloud_chunk">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/cloud_chunk">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>32000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>500</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Object models and keyframe views (object_discovery -> model_matcher on the robot's
         domain, and what the matchers share over the radio): samples of tens of kB, one
         instance per robot, every one needed: keep all, reliable, volatile; heartbeats every
         5 ms for the lockstep acknowledgements. (Measured: with the default profile, keep last
         10, and views keyed per keyframe, the radios' deliveries stopped being acknowledged
         after the seventh sample.) -->
    <data_writer profile_name="rt/rendezvous/object_models">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/object_models">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <data_writer profile_name="rt/rendezvous/object_views">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/object_views">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <data_writer profile_name="rt/rendezvous/shared_object_models">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/shared_object_models">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <data_writer profile_name="rt/rendezvous/shared_object_views">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/shared_object_views">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>64000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Local maps (Lazaro et al. Sec. IV-B) to every robot in range: a map larger than one
         Ethernet frame is several samples of one version and every part is needed, so keep
         all (the radio paces them); one instance per sending robot, up to 256 (Fast DDS wants
         max_samples >= max_instances * max_samples_per_instance). -->
    <data_writer profile_name="rt/rendezvous/local_map">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256000</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/local_map">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_ALL</kind>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>256000</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Loop closures addressed to one robot: each robot's latest sets, for late joiners too. -->
    <data_writer profile_name="rt/rendezvous/loop_closures">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/loop_closures">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>16</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- The mapper's graph for its own optimizer: only the latest snapshot matters. -->
    <data_writer profile_name="rt/rendezvous/local_graph">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/local_graph">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- The mapper's own objects for its map export, with each local graph: only the latest matters. -->
    <data_writer profile_name="rt/rendezvous/own_objects">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/own_objects">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- The robot's estimate in its team's frame after each team run: only the latest matters. -->
    <data_writer profile_name="rt/rendezvous/team_estimate">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/team_estimate">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>2</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Team beacons of robots in range: the latest few per robot. -->
    <data_writer profile_name="rt/rendezvous/team_beacon">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/team_beacon">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- A coordinator's call to optimise: every one matters, few per mission. -->
    <data_writer profile_name="rt/rendezvous/team_run">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/team_run">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>8</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- The lockstep clock: only the latest tick matters, and a component that joins late gets it. -->
    <data_writer profile_name="rt/rendezvous/clock">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/clock">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Clock acknowledgements: one instance per (robot, component); a newer ack supersedes an older one
         (the clock cannot move on before it has read the older). -->
    <data_writer profile_name="rt/rendezvous/clock_ack">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/clock_ack">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
    <!-- Radio link events, per (robot, peer): every up and down matters; late readers get the history. -->
    <data_writer profile_name="rt/rendezvous/link_status">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <!-- Lockstep: a tick is acknowledged only once the readers have acknowledged what was
           written in it, and readers acknowledge on a heartbeat (Fast DDS default: every 3 s). -->
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatPeriod>
      </times>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_writer>
    <data_reader profile_name="rt/rendezvous/link_status">
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>64</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
