# hexnav_mcap: an MCAP writer of hexnav's own (docs/recording.md): magic, Header, Schema,
# Channel and Message records in uncompressed Chunks with their MessageIndex records, DataEnd,
# then a Summary section (Schema, Channel, Statistics, ChunkIndex), SummaryOffset records,
# Footer, magic; CRC-32 of every chunk, of the data section and of the summary. Pure C++: no DDS
# (Debian has no MCAP library; this one is written from the format's specification).
add_library(hexnav_mcap src/writer.cpp src/crc32.cpp src/topic_recording.cpp)
target_include_directories(hexnav_mcap PUBLIC include)
target_link_libraries(hexnav_mcap PUBLIC hexnav_common hexnav_options PRIVATE hexnav_idl_schemas)

hexnav_add_test(NAME mcap_tests
  SOURCES test/mcap_writer_test.cpp
  LIBS hexnav_mcap
  LABELS unit)
