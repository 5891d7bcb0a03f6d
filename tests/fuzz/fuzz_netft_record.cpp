// What the Net F/T box sends over UDP 49152 (RDT): datagrams of 36-byte records, parsed as the client
// does (the whole datagram refused unless it is a multiple of 36 bytes), each record's sequence tracked,
// its status classified and described, and its counts turned into a wrench with the default calibration.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "netft_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  namespace netft = haptel::ur_rtde::netft;
  if (size == 0 || size % netft::kRecordSize != 0) return 0;  // the client drops such a datagram
  netft::SequenceTracker tracker;
  const netft::Calibration calibration;
  for (std::size_t off = 0; off < size; off += netft::kRecordSize) {
    const netft::Record r = netft::parse_record(data + off);
    uint32_t lost = 0;
    const auto verdict = tracker.update(r.rdt_sequence, &lost);
    if (verdict != netft::SequenceTracker::Verdict::kGap && lost != 0) std::abort();
    // A healthy record (status 0) names no condition and is never a fault; any other names its bits.
    const bool names_bits = netft::describe_status(r.status).find(": ") != std::string::npos;
    if (names_bits == (r.status == 0)) std::abort();
    if (r.status == 0 && netft::status_is_fault(r.status)) std::abort();
    for (const double w : netft::wrench_SI(r, calibration))
      if (!std::isfinite(w)) std::abort();
  }
  return 0;
}
