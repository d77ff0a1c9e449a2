# The bridge: hexnav's flight seen from outside (docs/bridge.md, docs/recording.md).
# dds/ (hexnav_bridge_dds): TopicTap, a read-only DDS reader of every hexnav topic (CDR as
# received plus the decoded sample), and the MCAP recorder of `hexnav mission --record`.
add_subdirectory(dds)
