/*
 * Wire format of the haptel armband serial link (host -> armband). Plain C (C99 / C++), no dependencies
 * beyond <stdint.h>: the host plug-in and the ATmega328P firmware both build against this header, so the
 * two ends cannot drift apart. The prose specification, with the reasons, is
 * WIRE_FORMAT.md next to this file.
 *
 * The link is a byte stream (UART 8N1, default 115200 baud; RN-42 SPP on the host side). Two formats:
 *
 *   paper  : 4 bytes   [m1][m2][m3][m4]                              (the paper's "four byte packet")
 *   framed : 7 bytes   [0xA5][seq][m1][m2][m3][m4][crc8]             (default)
 *
 *   m_i   motor intensity 0..255 = round(255 * x_i), x_i the runtime's intensity in [0,1] for actuator i
 *         of the site (Eq. 14's v_1..v_4, in the order the runtime's haptic map emits them; 0 = off).
 *   seq   0..255, +1 (mod 256) for every packet the host puts on this port, starting at 0 when the port is
 *         first opened; a receiver may use gaps to count lost packets but must accept any value.
 *   crc8  CRC-8/SMBUS over bytes 0..5 (start byte included): poly 0x07 (x^8+x^2+x+1), init 0x00,
 *         not reflected, xorout 0x00. Check value CRC("123456789") = 0xF4. Identical to avr-libc's
 *         _crc8_ccitt_update() from <util/crc16.h> when started at 0.
 *
 * Resynchronisation (framed): the receiver hunts for 0xA5, collects 7 bytes and checks the CRC. On a CRC
 * failure it drops only that start byte and hunts again from the following byte (0xA5 can occur in the
 * payload; a false start is rejected by the CRC). Paper format has no framing: a receiver starts a new
 * packet at the first byte after >= HAPTEL_ARMBAND_PAPER_IDLE_US of line idle; the host starts packets at
 * least HAPTEL_ARMBAND_MIN_SPACING_US apart and writes each packet with one write() call.
 *
 * Liveness: the host sends a packet (zeros included) at least every period (<= 0.4 s); the firmware
 * turns every motor off when no valid packet arrived for HAPTEL_ARMBAND_TIMEOUT_MS.
 */
#ifndef HAPTEL_ARMBAND_WIRE_FORMAT_H
#define HAPTEL_ARMBAND_WIRE_FORMAT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HAPTEL_ARMBAND_N_MOTORS 4
#define HAPTEL_ARMBAND_PAPER_LEN 4
#define HAPTEL_ARMBAND_FRAMED_LEN 7
#define HAPTEL_ARMBAND_START 0xA5u /* 1010 0101: neither idle-line 0xFF nor break/noise 0x00 */
#define HAPTEL_ARMBAND_CRC8_POLY 0x07u
#define HAPTEL_ARMBAND_CRC8_INIT 0x00u
#define HAPTEL_ARMBAND_CRC8_CHECK 0xF4u /* CRC of the ASCII bytes "123456789" */

/* Byte offsets inside a framed packet. */
#define HAPTEL_ARMBAND_OFS_START 0
#define HAPTEL_ARMBAND_OFS_SEQ 1
#define HAPTEL_ARMBAND_OFS_MOTORS 2
#define HAPTEL_ARMBAND_OFS_CRC 6

/* Timing contract. */
#define HAPTEL_ARMBAND_TIMEOUT_MS 500u      /* firmware: all motors off after this without a valid packet */
#define HAPTEL_ARMBAND_PAPER_IDLE_US 2000u  /* firmware, paper format: idle gap that starts a new packet */
#define HAPTEL_ARMBAND_MIN_SPACING_US 5000u /* host: minimum time between the starts of two packets */
#define HAPTEL_ARMBAND_DEFAULT_BAUD 115200u

/* One step of CRC-8/SMBUS (MSB first). */
static inline uint8_t haptel_armband_crc8_update(uint8_t crc, uint8_t byte) {
  uint8_t bit;
  crc = (uint8_t)(crc ^ byte);
  for (bit = 0; bit < 8; ++bit) {
    const unsigned shifted = (unsigned)crc << 1;
    crc = (uint8_t)((crc & 0x80u) ? (shifted ^ HAPTEL_ARMBAND_CRC8_POLY) : shifted);
  }
  return crc;
}

static inline uint8_t haptel_armband_crc8(const uint8_t* data, uint8_t len) {
  uint8_t crc = HAPTEL_ARMBAND_CRC8_INIT;
  uint8_t i;
  for (i = 0; i < len; ++i) crc = haptel_armband_crc8_update(crc, data[i]);
  return crc;
}

/* Writes a framed packet into out[HAPTEL_ARMBAND_FRAMED_LEN]. */
static inline void haptel_armband_encode_framed(uint8_t* out, uint8_t seq, const uint8_t* motors) {
  uint8_t i;
  out[HAPTEL_ARMBAND_OFS_START] = (uint8_t)HAPTEL_ARMBAND_START;
  out[HAPTEL_ARMBAND_OFS_SEQ] = seq;
  for (i = 0; i < HAPTEL_ARMBAND_N_MOTORS; ++i) out[HAPTEL_ARMBAND_OFS_MOTORS + i] = motors[i];
  out[HAPTEL_ARMBAND_OFS_CRC] = haptel_armband_crc8(out, HAPTEL_ARMBAND_OFS_CRC);
}

/* 1 when buf[0..6] is a valid framed packet (start byte and CRC), else 0. */
static inline int haptel_armband_framed_valid(const uint8_t* buf) {
  return buf[HAPTEL_ARMBAND_OFS_START] == HAPTEL_ARMBAND_START &&
         haptel_armband_crc8(buf, HAPTEL_ARMBAND_OFS_CRC) == buf[HAPTEL_ARMBAND_OFS_CRC];
}

/*
 * Test vectors (framed packets, computed with the bitwise CRC above and checked independently by
 * polynomial long division over GF(2) with 0x107):
 *   A5 00 00 00 00 00 | 5A     all off, seq 0 (the stop packet of a fresh port)
 *   A5 01 FF 80 40 00 | B9     x = 1.0, 0.5 (127.5 -> 128), 0.25 (63.75 -> 64), 0.0
 *   A5 2A 10 20 30 40 | F9
 *   A5 FF FF FF FF FF | BD
 *   A5 07 00 A5 00 A5 | 89     start byte value inside the payload
 * Paper packets are the four motor bytes alone, e.g. x = (1.0, 0.5, 0.25, 0) -> FF 80 40 00.
 */

#ifdef __cplusplus
}
#endif

#endif /* HAPTEL_ARMBAND_WIRE_FORMAT_H */
