<?xml version="1.0" encoding="UTF-8" ?>
<!-- QoS profiles of the wmr bus for the fastdds backend (Fast DDS 2.9 XML), loaded by name.
     The same four profiles for the cyclonedds backend are in cyclonedds_qos.yaml; the test
     bus_qos_files_agree checks that both files say the same. Participant, transport and discovery
     settings are not here: they are in deploy/dds/ (loopback-only by default).
     Durations: sec + nanosec. See docs/BUS.md.
     Every profile allows 1024 instances (Fast DDS's default is 10): a fleet's topics carry one
     instance per robot (docs/FLEET.md, at most 1000 robots). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- radio: best effort, keep last 1: a stale command is dropped, never queued. Deadline 75 ms = 1.5 T_s: a
         missed 50 ms cycle is seen. Lifespan 100 ms = 2 T_s: no command older than that is applied. -->
    <data_writer profile_name="radio">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>0</sec><nanosec>75000000</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>0</sec><nanosec>100000000</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>

    <!-- radio_flow: radio + a flow controller holding the writer to the 4800 bit/s radio (480 B/s with 8N1):
         240 B per 500 ms. Asynchronous publication (required by flow controllers) and no
         data-sharing (data-sharing bypasses flow controllers). -->
    <data_writer profile_name="radio_flow">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>0</sec><nanosec>75000000</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>0</sec><nanosec>100000000</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <throughputController>
        <bytesPerPeriod>240</bytesPerPeriod>
        <periodMillisecs>500</periodMillisecs>
      </throughputController>
    </data_writer>

    <!-- state: reliable, keep last 1, transient local: a late or restarted process gets the latest
         value. Automatic liveliness, lease 1 s. -->
    <data_writer profile_name="state">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <!-- a reader acknowledges on a heartbeat: a writer's last value is known to be delivered
             (component::flush_writers at a component's end) within 10 ms, not the default 3 s.
             Sent only while a sample is unacknowledged. -->
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- command: reliable, keep last 64, transient local: tasks and their status are never lost and a
         late joiner gets the recent ones. Automatic liveliness, lease 1 s. -->
    <data_writer profile_name="command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>65536</max_samples><max_instances>1024</max_instances><max_samples_per_instance>64</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <times>
        <!-- a lost or late-joining sample is repaired within 10 ms, not the default 3 s -->
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- telemetry: reliable, keep last 200 (10 s at 20 Hz): the recorder loses nothing at nominal rates. -->
    <data_writer profile_name="telemetry">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos><max_samples>204800</max_samples><max_instances>1024</max_instances><max_samples_per_instance>200</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>

    <!-- lockstep: reliable, keep all, transient local, no deadline or lifespan: every per-period topic
         in lockstep mode (wheel_cmd, encoders, clock, pose, reference, control_state,
         ground_truth). Nothing is ever dropped: a lost command would stall the handshake, a
         lost sample would leave the recording incomplete; a slow reader slows the run instead
         (the writer blocks on a full history). Transient local: a reader whose discovery
         completes a moment after the first samples (the robot starts once it sees its clock
         readers, not once every other writer has seen its readers) still gets them all; acked
         samples are freed when the history (2000 per instance) is full, so memory stays bounded.
         The radio's losses are modelled in the emulator. -->
    <data_writer profile_name="lockstep">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>2048000</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
        <!-- no data-sharing: the SHM transport was faster for the lockstep chain (the eight:
             1.60 s against 1.74 s, docs/PERFORMANCE.md) -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- monitor: what a live tool (wmr topic echo/hz) reads with: best effort, keep last 16, volatile, no
         deadline, lease infinite: it matches every writer of every profile and never slows one down
         (no acknowledgements). Reader side only in use; the writer side mirrors it. -->
    <data_writer profile_name="monitor">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>1024</max_instances><max_samples_per_instance>16</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>

    <!-- monitor_latched: reliable, keep last 1, transient local, no deadline, lease infinite: matches
         every reliable transient-local writer (state, command, lockstep) and gets its newest sample at
         once, as a late joiner; keep last 1, so it never holds a keep-all writer back. -->
    <data_writer profile_name="monitor_latched">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_writer>

    <!-- radio (reader side) -->
    <data_reader profile_name="radio">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>0</sec><nanosec>75000000</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>0</sec><nanosec>100000000</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- radio_flow (reader side) -->
    <data_reader profile_name="radio_flow">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>0</sec><nanosec>75000000</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>0</sec><nanosec>100000000</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- state (reader side) -->
    <data_reader profile_name="state">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_reader>

    <!-- command (reader side) -->
    <data_reader profile_name="command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><max_samples>65536</max_samples><max_instances>1024</max_instances><max_samples_per_instance>64</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_reader>

    <!-- telemetry (reader side) -->
    <data_reader profile_name="telemetry">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos>
        <resourceLimitsQos><max_samples>204800</max_samples><max_instances>1024</max_instances><max_samples_per_instance>200</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- lockstep (reader side): reliable, keep all, transient local, no deadline or lifespan. -->
    <data_reader profile_name="lockstep">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>2048000</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>100</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
        <!-- no data-sharing: the SHM transport was faster for the lockstep chain (the eight:
             1.60 s against 1.74 s, docs/PERFORMANCE.md) -->
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- monitor (reader side) -->
    <data_reader profile_name="monitor">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos><max_samples>16384</max_samples><max_instances>1024</max_instances><max_samples_per_instance>16</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- monitor_latched (reader side) -->
    <data_reader profile_name="monitor_latched">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline>
          <period><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></period>
        </deadline>
        <lifespan>
          <duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></duration>
        </lifespan>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>DURATION_INFINITY</sec><nanosec>DURATION_INFINITY</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

  </profiles>
</dds>
