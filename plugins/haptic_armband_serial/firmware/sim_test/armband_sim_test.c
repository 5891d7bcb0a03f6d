/*
 * armband_firmware_sim_test ELF: the armband firmware in simavr (ATmega328P, 8 MHz). Bytes go into the
 * simulated UART, the four motor pins are watched through the I/O port's pin IRQs, and each check
 * compares what the pins did with what the wire format says they must do:
 *   - UART set up for 115200 8N1 with U2X from 8 MHz; PWM timers in 8-bit fast PWM at 3.9 kHz;
 *   - framed: duty of each pin = intensity / 255 for the header's test vectors and seeded random packets,
 *     a corrupted packet is rejected, the receiver resynchronises after a dropped byte and after noise;
 *   - paper: 4-byte bursts drive the pins; bursts of 3, 5 or 8 bytes and framed packets are discarded;
 *   - timeout: every pin low 500 ms (+1 ms tick) after the last valid packet's last byte, not before;
 *     packets at the host's longest period (400 ms) keep the motors on; invalid packets do not.
 * Prints one line per check and ends with "N passed, M failed"; exit status 0 only if all passed.
 */
#include "armband_sim.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wire_format.h"

/* ATmega328P data-space addresses (avr-libc <avr/iom328p.h>, I/O registers + 0x20). */
enum {
  REG_PORTB = 0x25,
  REG_PORTD = 0x2B,
  REG_TCCR0A = 0x44,
  REG_TCCR0B = 0x45,
  REG_OCR0A = 0x47,
  REG_OCR0B = 0x48,
  REG_TCCR2A = 0xB0,
  REG_TCCR2B = 0xB1,
  REG_OCR2A = 0xB3,
  REG_OCR2B = 0xB4,
  REG_UCSR0A = 0xC0,
  REG_UCSR0B = 0xC1,
  REG_UCSR0C = 0xC2,
  REG_UBRR0L = 0xC4,
  REG_UBRR0H = 0xC5,
};

/* Per motor m1..m4: timer control register, its COMx1 bit, compare register, port and pin bit. */
static const struct {
  const char* name;
  uint16_t tccra;
  uint8_t com1;
  uint16_t ocr;
  uint16_t port;
  uint8_t bit;
} k_motor[4] = {
    {"m1 OC0A/PD6", REG_TCCR0A, 1u << 7, REG_OCR0A, REG_PORTD, 6},
    {"m2 OC0B/PD5", REG_TCCR0A, 1u << 5, REG_OCR0B, REG_PORTD, 5},
    {"m3 OC2A/PB3", REG_TCCR2A, 1u << 7, REG_OCR2A, REG_PORTB, 3},
    {"m4 OC2B/PD3", REG_TCCR2A, 1u << 5, REG_OCR2B, REG_PORTD, 3},
};

/* Fast PWM at clk/8 with TOP 0xFF: one period is 8 * 256 cycles. */
#define PWM_PERIOD_CYCLES 2048.0
/* Duty is measured over whole PWM periods, so it is exact up to the few cycles by which simavr delivers a
 * pin edge late (an instruction boundary): 3 cycles of 2048. */
#define DUTY_TOL (3.0 / PWM_PERIOD_CYCLES)
/* The design bound: the nearest k/256 is within 1/512 of intensity / 255. */
#define DUTY_DESIGN_TOL (1.0 / 512.0)
#define TIMEOUT_MS ((double)HAPTEL_ARMBAND_TIMEOUT_MS)

/* The duty the 8-bit fast-PWM timer should make for intensity v in 1..254, worked out the long way: try
 * every compare value and keep the one whose duty (ocr + 1) / 256 is nearest to v / 255. */
static int nearest_ocr(unsigned v) {
  int best = 0;
  for (int ocr = 1; ocr < 256; ++ocr)
    if (fabs((ocr + 1) / 256.0 - v / 255.0) < fabs((best + 1) / 256.0 - v / 255.0)) best = ocr;
  return best;
}

/* Signed milliseconds from `from` to `to` (cycles): an edge before the reference shows up negative. */
static double since_ms(uint64_t to, uint64_t from) {
  return (double)((int64_t)to - (int64_t)from) * 1000.0 / ARMBAND_SIM_F_CPU;
}

static int g_passed;
static int g_failed;
static const char* g_elf;

static void check(int ok, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  printf("%s  ", ok ? "PASS" : "FAIL");
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  if (ok)
    ++g_passed;
  else
    ++g_failed;
}

static void framed(uint8_t out[HAPTEL_ARMBAND_FRAMED_LEN], uint8_t seq, uint8_t m1, uint8_t m2, uint8_t m3,
                   uint8_t m4) {
  const uint8_t m[4] = {m1, m2, m3, m4};
  haptel_armband_encode_framed(out, seq, m);
}

/* Measures every pin over window_ms and checks it against the intensities; also checks the registers
 * behind it, so a pin that happens to toggle right for the wrong reason is caught too. */
static void expect_motors(armband_sim* s, const uint8_t want[4], const char* what) {
  armband_sim_measure_begin(s);
  if (armband_sim_run_ms(s, 20.0) != 0) {
    check(0, "%s: simulation ran", what);
    return;
  }
  for (int i = 0; i < 4; ++i) {
    double period = 0.0;
    const double duty = armband_sim_duty(s, i, &period);
    const double expected = want[i] / 255.0;
    int regs_ok;
    const uint8_t tccra = armband_sim_reg(s, k_motor[i].tccra);
    const uint8_t port = armband_sim_reg(s, k_motor[i].port);
    const int port_high = (port >> k_motor[i].bit) & 1;
    if (want[i] == 0 || want[i] == 255) {
      regs_ok = !(tccra & k_motor[i].com1) && port_high == (want[i] == 255);
      check(regs_ok && duty == expected && armband_sim_edges(s, i) == 0,
            "%s: %s intensity %3u -> constant %s (duty %.4f, %u edges)", what, k_motor[i].name, want[i],
            want[i] ? "high" : "low", duty, armband_sim_edges(s, i));
    } else {
      const int ocr_model = nearest_ocr(want[i]);
      const double duty_model = (ocr_model + 1) / 256.0;
      regs_ok = (tccra & k_motor[i].com1) && armband_sim_reg(s, k_motor[i].ocr) == ocr_model;
      check(regs_ok && fabs(duty - duty_model) <= DUTY_TOL && fabs(duty - expected) <= DUTY_DESIGN_TOL + DUTY_TOL &&
                fabs(period - PWM_PERIOD_CYCLES) < 1.0,
            "%s: %s intensity %3u -> duty %.5f (v/255 %.5f, err %+.5f; timer model %.5f), period %.1f cycles = "
            "%.1f Hz, OCR %u",
            what, k_motor[i].name, want[i], duty, expected, duty - expected, duty_model, period,
            period > 0 ? ARMBAND_SIM_F_CPU / period : 0.0, armband_sim_reg(s, k_motor[i].ocr));
    }
  }
}

static int start(armband_sim* s, int format_pin_level) {
  if (armband_sim_start(s, g_elf, format_pin_level, 5.0) != 0) {
    check(0, "firmware %s boots in simavr", g_elf);
    return -1;
  }
  return 0;
}

/* Sends a burst and runs until every byte has been taken in by the UART (plus the paper idle gap and
 * margin, so a paper packet is applied too). Returns the arrival cycle of the burst's last byte. */
static uint64_t send_and_settle(armband_sim* s, const uint8_t* bytes, unsigned n) {
  const uint32_t before = s->rx_bytes_arrived;
  armband_sim_send(s, bytes, n);
  armband_sim_run_ms(s, 5.0);
  check(s->rx_bytes_arrived == before + n, "UART delivered all %u bytes of the burst (%u)", n,
        s->rx_bytes_arrived - before);
  return s->last_rx_arrival;
}

/* The baud rate the firmware was built for (CMake HAPTEL_ARMBAND_BAUD). */
#ifndef ARMBAND_SIM_EXPECT_BAUD
#define ARMBAND_SIM_EXPECT_BAUD HAPTEL_ARMBAND_DEFAULT_BAUD
#endif

/* The double-speed divider with the smallest rate error, by trying them all. For 115200 by hand:
 * 8e6 / (8 * 115200) = 8.68 -> 9 -> UBRR 8 -> 111111 baud, -3.55 %; normal speed could only give
 * 125000 (+8.5 %), outside the datasheet's +4.58/-4.54 % total for 8N1. */
static unsigned best_u2x_ubrr(double baud) {
  unsigned best = 0;
  for (unsigned u = 1; u < 4096; ++u)
    if (fabs(ARMBAND_SIM_F_CPU / (8.0 * (u + 1)) - baud) < fabs(ARMBAND_SIM_F_CPU / (8.0 * (best + 1)) - baud))
      best = u;
  return best;
}

static void test_uart_and_timer_setup(void) {
  armband_sim s;
  if (start(&s, 1) != 0) return;
  const unsigned ubrr = armband_sim_reg(&s, REG_UBRR0L) | (armband_sim_reg(&s, REG_UBRR0H) << 8);
  const int u2x = armband_sim_reg(&s, REG_UCSR0A) & (1u << 1);
  const double baud = ARMBAND_SIM_F_CPU / ((u2x ? 8.0 : 16.0) * (ubrr + 1));
  const double err = baud / ARMBAND_SIM_EXPECT_BAUD - 1.0;
  /* Double-speed 8N1 tolerates +3.90/-4.00 % total error (ATmega328P datasheet, USART operating range). */
  check(ubrr == best_u2x_ubrr(ARMBAND_SIM_EXPECT_BAUD) && u2x && err < 0.039 && err > -0.040,
        "UART: UBRR0=%u U2X0=%d -> %.0f baud, error %+.2f %% vs %u", ubrr, u2x ? 1 : 0, baud, 100.0 * err,
        (unsigned)ARMBAND_SIM_EXPECT_BAUD);
  check(armband_sim_reg(&s, REG_UCSR0C) == 0x06, "UART: UCSR0C=0x%02x is asynchronous 8N1 (0x06)",
        armband_sim_reg(&s, REG_UCSR0C));
  check((armband_sim_reg(&s, REG_UCSR0B) & 0x90) == 0x90, "UART: receiver and RX interrupt on (UCSR0B=0x%02x)",
        armband_sim_reg(&s, REG_UCSR0B));
  /* WGM = 3 (fast PWM, TOP 0xFF; WGMn2 in TCCRnB clear), CS = 2 (clk/8) on both timers. */
  check((armband_sim_reg(&s, REG_TCCR0A) & 3) == 3 && (armband_sim_reg(&s, REG_TCCR0B) & 0x0F) == 2 &&
            (armband_sim_reg(&s, REG_TCCR2A) & 3) == 3 && (armband_sim_reg(&s, REG_TCCR2B) & 0x0F) == 2,
        "PWM: Timer0 and Timer2 in 8-bit fast PWM at clk/8 (TCCR0A/B=%02x/%02x TCCR2A/B=%02x/%02x)",
        armband_sim_reg(&s, REG_TCCR0A), armband_sim_reg(&s, REG_TCCR0B), armband_sim_reg(&s, REG_TCCR2A),
        armband_sim_reg(&s, REG_TCCR2B));
  const uint8_t zero[4] = {0, 0, 0, 0};
  expect_motors(&s, zero, "boot, no packet yet");
  armband_sim_stop(&s);
}

static void test_framed_duty(void) {
  armband_sim s;
  if (start(&s, 1) != 0) return;

  /* The header's test vectors, as literal bytes: the CRC the firmware checks is not the one used here. */
  const uint8_t v1[7] = {0xA5, 0x01, 0xFF, 0x80, 0x40, 0x00, 0xB9};
  const uint8_t v2[7] = {0xA5, 0x2A, 0x10, 0x20, 0x30, 0x40, 0xF9};
  send_and_settle(&s, v1, 7);
  expect_motors(&s, v1 + 2, "framed vector A5 01 FF 80 40 00 B9");
  send_and_settle(&s, v2, 7);
  expect_motors(&s, v2 + 2, "framed vector A5 2A 10 20 30 40 F9");

  uint8_t pkt[7];
  framed(pkt, 0, 0, 0, 0, 0);
  check(pkt[6] == 0x5A, "encoder reproduces the header's vector A5 00 00 00 00 00 | 5A (got %02X)", pkt[6]);

  /* Seeded random intensities, including the edges 1 and 254 on every motor once. */
  uint8_t want[4] = {1, 254, 1, 254};
  framed(pkt, 3, want[0], want[1], want[2], want[3]);
  send_and_settle(&s, pkt, 7);
  expect_motors(&s, want, "framed 01 FE 01 FE");
  srand(7);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 4; ++i) want[i] = (uint8_t)(rand() & 0xFF);
    framed(pkt, (uint8_t)(10 + k), want[0], want[1], want[2], want[3]);
    send_and_settle(&s, pkt, 7);
    char what[64];
    snprintf(what, sizeof what, "framed random %02X %02X %02X %02X", want[0], want[1], want[2], want[3]);
    expect_motors(&s, want, what);
  }
  armband_sim_stop(&s);
}

static void test_framed_resync(void) {
  armband_sim s;
  if (start(&s, 1) != 0) return;
  uint8_t good[7];
  framed(good, 1, 0x40, 0x80, 0xC0, 0x20);
  send_and_settle(&s, good, 7);
  expect_motors(&s, good + 2, "framed before the faults");

  /* One bit flipped in m2: CRC must fail, the motors keep the previous packet. */
  uint8_t bad[7];
  framed(bad, 2, 0x10, 0x10, 0x10, 0x10);
  bad[3] ^= 0x04;
  send_and_settle(&s, bad, 7);
  expect_motors(&s, good + 2, "corrupted packet (bit flip in m2) rejected");

  /* A packet with its m3 byte lost, followed at once by a good one: the 7 bytes collected from the first
   * start byte fail the CRC and the receiver finds the next packet's start inside them. */
  uint8_t lost[7], next[7], stream[13];
  framed(lost, 3, 0xEE, 0xEE, 0xEE, 0xEE);
  framed(next, 4, 0x30, 0x60, 0x90, 0xF0);
  memcpy(stream, lost, 4);         /* A5 seq m1 m2 */
  memcpy(stream + 4, lost + 5, 2); /* m4 crc: m3 lost */
  memcpy(stream + 6, next, 7);
  send_and_settle(&s, stream, 13);
  expect_motors(&s, next + 2, "resync after a dropped byte (packet with m3 lost, then a good one)");

  /* Line noise, a truncated start, then the header's vector with start-byte values in its payload. */
  const uint8_t noisy[] = {0x00, 0xFF, 0xA5, 0x13, 0xA5, 0x07, 0x00, 0xA5, 0x00, 0xA5, 0x89};
  send_and_settle(&s, noisy, sizeof noisy);
  const uint8_t want_noisy[4] = {0x00, 0xA5, 0x00, 0xA5};
  expect_motors(&s, want_noisy, "resync after noise, payload holding 0xA5 (vector A5 07 00 A5 00 A5 89)");

  /* Two good packets back to back: both are taken, the later one wins. */
  uint8_t two[14];
  framed(two, 5, 1, 2, 3, 4);
  framed(two + 7, 6, 0x55, 0xAA, 0x55, 0xAA);
  send_and_settle(&s, two, 14);
  expect_motors(&s, two + 7 + 2, "two packets merged into one burst");

  /* A paper packet on a framed link is noise. */
  const uint8_t paper_pkt[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  send_and_settle(&s, paper_pkt, 4);
  expect_motors(&s, two + 7 + 2, "paper packet ignored in framed mode");

  uint8_t off[7];
  framed(off, 7, 0, 0, 0, 0);
  send_and_settle(&s, off, 7);
  expect_motors(&s, off + 2, "all-zero packet switches every motor off");
  armband_sim_stop(&s);
}

static void test_paper(void) {
  armband_sim s;
  if (start(&s, 0) != 0) return; /* jumper PC0 to GND: paper */
  const uint8_t p1[4] = {0xFF, 0x80, 0x40, 0x00};
  send_and_settle(&s, p1, 4);
  expect_motors(&s, p1, "paper FF 80 40 00");
  const uint8_t p2[4] = {0x20, 0x00, 0xFF, 0xC8};
  send_and_settle(&s, p2, 4);
  expect_motors(&s, p2, "paper 20 00 FF C8");

  const uint8_t short_burst[3] = {0x11, 0x22, 0x33};
  send_and_settle(&s, short_burst, 3);
  expect_motors(&s, p2, "paper burst of 3 bytes (one lost) discarded");
  const uint8_t long_burst[5] = {0x11, 0x22, 0x33, 0x44, 0x55};
  send_and_settle(&s, long_burst, 5);
  expect_motors(&s, p2, "paper burst of 5 bytes discarded");
  uint8_t fr[7];
  framed(fr, 1, 0x10, 0x10, 0x10, 0x10);
  send_and_settle(&s, fr, 7);
  expect_motors(&s, p2, "framed packet (7-byte burst) discarded in paper mode");

  /* Two packets 1 ms apart: less than the 2 ms idle rule, so one 8-byte burst, discarded. */
  const uint8_t a[4] = {0x01, 0x01, 0x01, 0x01};
  armband_sim_send(&s, a, 4);
  armband_sim_run_ms(&s, 1.0);
  armband_sim_send(&s, a, 4);
  armband_sim_run_ms(&s, 5.0);
  expect_motors(&s, p2, "paper packets 1 ms apart (< 2 ms idle) discarded as one 8-byte burst");

  /* The same 1 ms apart would be fine at 3 ms: two bursts, the later wins. */
  const uint8_t b[4] = {0x90, 0x91, 0x92, 0x93};
  armband_sim_send(&s, a, 4);
  armband_sim_run_ms(&s, 3.0);
  armband_sim_send(&s, b, 4);
  armband_sim_run_ms(&s, 5.0);
  expect_motors(&s, b, "paper packets 3 ms apart taken as two, the later wins");

  /* Timeout in paper format, measured from the last byte of the last valid burst. */
  const uint64_t t_last = send_and_settle(&s, p1, 4);
  armband_sim_run_until_cycle(&s, t_last + (uint64_t)((TIMEOUT_MS - 1.0) * 8000.0));
  const int still_on = s.pins[0].level == 1; /* m1 = 0xFF: constant high while on */
  armband_sim_run_until_cycle(&s, t_last + (uint64_t)((TIMEOUT_MS + 3.0) * 8000.0));
  const double off_ms = since_ms(s.pins[0].last_change, t_last);
  check(still_on && s.pins[0].level == 0 && off_ms >= TIMEOUT_MS && off_ms <= TIMEOUT_MS + 1.5,
        "paper timeout: m1 on at %.0f ms, off %.3f ms after the last byte", TIMEOUT_MS - 1.0, off_ms);
  armband_sim_stop(&s);
}

/* Cycle of the latest edge of any motor pin. */
static uint64_t last_edge_any(const armband_sim* s) {
  uint64_t last = 0;
  for (int i = 0; i < 4; ++i)
    if (s->pins[i].last_change > last) last = s->pins[i].last_change;
  return last;
}

static int all_low(const armband_sim* s) {
  for (int i = 0; i < 4; ++i)
    if (s->pins[i].level) return 0;
  return 1;
}

/* Every motor of `want` active in the 1 ms before `at` (PWM pins toggle, 255 pins stay high). */
static int motors_active_before(armband_sim* s, uint64_t at, const uint8_t want[4]) {
  armband_sim_run_until_cycle(s, at - 8000u);
  armband_sim_measure_begin(s);
  armband_sim_run_until_cycle(s, at);
  for (int i = 0; i < 4; ++i) {
    const int on = want[i] == 255 ? s->pins[i].level == 1 && armband_sim_edges(s, i) == 0
                                  : armband_sim_edges(s, i) >= 6; /* 3.9 kHz: ~7.8 edges per ms */
    if (want[i] && !on) return 0;
  }
  return 1;
}

static void test_timeout(void) {
  armband_sim s;
  if (start(&s, 1) != 0) return;
  const uint64_t ms = ARMBAND_SIM_F_CPU / 1000u;
  uint8_t pkt[7];
  const uint8_t want[4] = {0xFF, 0x80, 0x40, 0x01};
  framed(pkt, 1, want[0], want[1], want[2], want[3]);

  /* Single packet, then silence. */
  uint64_t t_last = send_and_settle(&s, pkt, 7);
  check(motors_active_before(&s, t_last + 4995u * ms / 10u, want),
        "timeout: all four motors still on from 498.5 to 499.5 ms after the last byte");
  armband_sim_run_until_cycle(&s, t_last + 503u * ms);
  double off_ms = since_ms(last_edge_any(&s), t_last);
  const double m1_off_ms = since_ms(s.pins[0].last_change, t_last);
  check(all_low(&s) && off_ms >= TIMEOUT_MS - PWM_PERIOD_CYCLES / 8000.0 && off_ms <= TIMEOUT_MS + 1.5 &&
            m1_off_ms >= TIMEOUT_MS && m1_off_ms <= TIMEOUT_MS + 1.5,
        "timeout: every pin low %.3f ms after the last byte (m1, constant-high, fell at %.3f ms)", off_ms, m1_off_ms);
  armband_sim_measure_begin(&s);
  armband_sim_run_ms(&s, 50.0);
  check(all_low(&s) &&
            armband_sim_edges(&s, 0) + armband_sim_edges(&s, 1) + armband_sim_edges(&s, 2) + armband_sim_edges(&s, 3) ==
                0,
        "timeout: pins stay low afterwards (no edge in 50 ms)");

  /* Packets at the host's longest period keep the motors on; the timeout counts from the last one. */
  for (int k = 0; k < 3; ++k) {
    framed(pkt, (uint8_t)(2 + k), want[0], want[1], want[2], want[3]);
    t_last = send_and_settle(&s, pkt, 7);
    if (k < 2) {
      const int on = motors_active_before(&s, t_last + 399u * ms, want);
      check(on, "keep-alive: motors on 399 ms after packet %d of a 400 ms stream", k + 1);
      armband_sim_run_until_cycle(&s, t_last + 400u * ms);
    }
  }
  check(motors_active_before(&s, t_last + 4995u * ms / 10u, want), "keep-alive: on 499.5 ms after the last packet");
  armband_sim_run_until_cycle(&s, t_last + 503u * ms);
  off_ms = since_ms(s.pins[0].last_change, t_last);
  check(all_low(&s) && off_ms >= TIMEOUT_MS && off_ms <= TIMEOUT_MS + 1.5,
        "keep-alive: off %.3f ms after the last of the stream", off_ms);

  /* Invalid packets do not extend the timeout. */
  framed(pkt, 9, want[0], want[1], want[2], want[3]);
  t_last = send_and_settle(&s, pkt, 7);
  uint8_t bad[7];
  framed(bad, 10, want[0], want[1], want[2], want[3]);
  bad[6] ^= 0x80;
  armband_sim_run_until_cycle(&s, t_last + 200u * ms);
  send_and_settle(&s, bad, 7);
  armband_sim_run_until_cycle(&s, t_last + 400u * ms);
  send_and_settle(&s, bad, 7);
  armband_sim_run_until_cycle(&s, t_last + 503u * ms);
  off_ms = since_ms(s.pins[0].last_change, t_last);
  check(all_low(&s) && off_ms >= TIMEOUT_MS && off_ms <= TIMEOUT_MS + 1.5,
        "bad-CRC packets at 200 and 400 ms do not extend it: off %.3f ms after the last valid packet", off_ms);

  /* A valid packet after the timeout switches the motors on again. */
  send_and_settle(&s, pkt, 7);
  expect_motors(&s, want, "motors back on after a timeout");
  armband_sim_stop(&s);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s FIRMWARE.elf\n", argv[0]);
    return 2;
  }
  g_elf = argv[1];
  test_uart_and_timer_setup();
  test_framed_duty();
  test_framed_resync();
  test_paper();
  test_timeout();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 && g_passed > 0 ? 0 : 1;
}
