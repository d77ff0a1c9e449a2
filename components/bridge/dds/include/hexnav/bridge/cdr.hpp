#pragma once

// A sample of a generated type as the CDR Cyclone puts on the wire: the 4-byte encapsulation
// header (CDR_LE, XCDR1: every hexnav struct is @final) and the payload written by Cyclone's own
// serializer (dds_stream_write over the type's ops), padded to 4 bytes with the padding count in
// the header's options as Cyclone writes it. No participant or domain is needed: `hexnav fly`
// records with it (docs/recording.md).
#include <dds/dds.h>

#include <string>

#include "hexnav/dds/topics.hpp"

namespace hexnav::bridge {

std::string to_cdr(const dds_topic_descriptor_t* desc, const void* sample);

template <class T>
std::string to_cdr(const T& sample) {
  return to_cdr(dds::TopicTraits<T>::descriptor(), &sample);
}

}  // namespace hexnav::bridge
