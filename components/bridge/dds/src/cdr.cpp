#include "hexnav/bridge/cdr.hpp"

#include <dds/ddsi/ddsi_cdrstream.h>

namespace hexnav::bridge {

std::string to_cdr(const dds_topic_descriptor_t* desc, const void* sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1 /* XCDR1 */);
  dds_stream_write(&os, static_cast<const char*>(sample), desc->m_ops);
  const std::uint32_t n = os.m_index;
  const std::uint32_t pad = (4 - n % 4) % 4;
  std::string out;
  out.reserve(4 + n + pad);
  // CDR_LE (0x0001, big-endian identifier), options: the padding count in the low 2 bits.
  out.push_back('\x00');
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(pad));
  out.append(reinterpret_cast<const char*>(os.m_buffer), n);
  out.append(pad, '\0');
  dds_ostream_fini(&os);
  return out;
}

}  // namespace hexnav::bridge
