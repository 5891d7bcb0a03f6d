#include "packet_parser.h"

/* Paper bursts longer than this many bytes are all "too long"; the counter saturates here. */
#define PAPER_LEN_SATURATED (HAPTEL_ARMBAND_PAPER_LEN + 1u)

void armband_parser_init(armband_parser* p, uint8_t format) {
  uint8_t i;
  p->format = format;
  p->len = 0;
  for (i = 0; i < HAPTEL_ARMBAND_FRAMED_LEN; ++i) p->buf[i] = 0;
  p->burst_open = 0;
  p->burst_bad = 0;
  p->last_byte_us = 0;
  p->packet_us = 0;
  p->n_valid = 0;
  p->n_rejected = 0;
}

/* Wrap-safe "at least idle_us passed from then to now" on the free-running 32-bit microsecond clock. */
static uint8_t idle_since(uint32_t then_us, uint32_t now_us) {
  return (int32_t)(now_us - then_us) >= (int32_t)HAPTEL_ARMBAND_PAPER_IDLE_US;
}

/* Ends the current paper burst; it is a packet when it held exactly four good bytes. */
static uint8_t close_paper_burst(armband_parser* p, uint8_t motors[HAPTEL_ARMBAND_N_MOTORS]) {
  uint8_t i;
  const uint8_t ok = (uint8_t)(p->len == HAPTEL_ARMBAND_PAPER_LEN && !p->burst_bad);
  p->burst_open = 0;
  if (!ok) {
    ++p->n_rejected;
    return 0;
  }
  for (i = 0; i < HAPTEL_ARMBAND_N_MOTORS; ++i) motors[i] = p->buf[i];
  p->packet_us = p->last_byte_us;
  ++p->n_valid;
  return 1;
}

static uint8_t feed_paper(armband_parser* p, uint8_t byte, uint8_t rx_error, uint32_t t_us,
                          uint8_t motors[HAPTEL_ARMBAND_N_MOTORS]) {
  uint8_t closed = 0;
  if (p->burst_open && idle_since(p->last_byte_us, t_us)) closed = close_paper_burst(p, motors);
  if (!p->burst_open) {
    p->burst_open = 1;
    p->burst_bad = 0;
    p->len = 0;
  }
  if (p->len < HAPTEL_ARMBAND_PAPER_LEN) p->buf[p->len] = byte;
  if (p->len < PAPER_LEN_SATURATED) ++p->len;
  if (rx_error) p->burst_bad = 1;
  p->last_byte_us = t_us;
  return closed;
}

/* After a CRC failure: forget buf[0] (the false start) and keep whatever follows from the next start
 * byte on, since the real packet may begin inside the bytes already collected. */
static void drop_false_start(armband_parser* p) {
  uint8_t from = 1;
  uint8_t i;
  while (from < p->len && p->buf[from] != HAPTEL_ARMBAND_START) ++from;
  for (i = 0; (uint8_t)(from + i) < p->len; ++i) p->buf[i] = p->buf[from + i];
  p->len = (uint8_t)(p->len - from);
}

static uint8_t feed_framed(armband_parser* p, uint8_t byte, uint32_t t_us, uint8_t motors[HAPTEL_ARMBAND_N_MOTORS]) {
  uint8_t i;
  p->last_byte_us = t_us;
  if (p->len == 0 && byte != HAPTEL_ARMBAND_START) return 0; /* hunting for a start byte */
  p->buf[p->len++] = byte;
  if (p->len < HAPTEL_ARMBAND_FRAMED_LEN) return 0;
  if (!haptel_armband_framed_valid(p->buf)) {
    ++p->n_rejected;
    drop_false_start(p);
    return 0;
  }
  for (i = 0; i < HAPTEL_ARMBAND_N_MOTORS; ++i) motors[i] = p->buf[HAPTEL_ARMBAND_OFS_MOTORS + i];
  p->packet_us = t_us;
  p->len = 0;
  ++p->n_valid;
  return 1;
}

uint8_t armband_parser_feed(armband_parser* p, uint8_t byte, uint8_t rx_error, uint32_t t_us,
                            uint8_t motors[HAPTEL_ARMBAND_N_MOTORS]) {
  /* In framed a byte with a UART error is fed as it is: the CRC rejects the packet it belongs to. */
  if (p->format == ARMBAND_FORMAT_PAPER) return feed_paper(p, byte, rx_error, t_us, motors);
  return feed_framed(p, byte, t_us, motors);
}

uint8_t armband_parser_poll(armband_parser* p, uint32_t now_us, uint8_t motors[HAPTEL_ARMBAND_N_MOTORS]) {
  if (p->format != ARMBAND_FORMAT_PAPER || !p->burst_open) return 0;
  if (!idle_since(p->last_byte_us, now_us)) return 0;
  return close_paper_burst(p, motors);
}
