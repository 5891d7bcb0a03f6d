/*
 * haptel armband firmware: bytes from the RN-42 on the UART -> packets (paper or framed, wire_format.h)
 * -> four PWM motors; all motors off 500 ms after the last valid packet.
 *
 * Interrupts: USART_RX queues stamped bytes, TIMER1_COMPA keeps time and enforces the timeout. The main
 * loop decodes, applies packets and sleeps (idle mode keeps the timers and the UART running).
 */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <util/atomic.h>
#include <util/delay.h>

#include "board.h"
#include "clock.h"
#include "link_timeout.h"
#include "motors.h"
#include "packet_parser.h"
#include "uart_rx.h"

#ifndef ARMBAND_DEFAULT_FORMAT
#define ARMBAND_DEFAULT_FORMAT ARMBAND_FORMAT_FRAMED
#endif

/* A watchdog reset left enabled would keep resetting the chip: switch it off before main() runs. */
void early_wdt_off(void) __attribute__((naked, used, section(".init3")));
void early_wdt_off(void) {
  MCUSR = 0;
  wdt_disable();
}

static uint8_t read_format_jumper(void) {
  DDRC &= (uint8_t)~_BV(ARMBAND_FORMAT_PIN_BIT);
  PORTC |= _BV(ARMBAND_FORMAT_PIN_BIT); /* pull-up: open jumper reads high */
  _delay_us(20);                        /* let the pull-up charge the pin */
  const uint8_t jumpered = (uint8_t) !(PINC & _BV(ARMBAND_FORMAT_PIN_BIT));
  PORTC &= (uint8_t)~_BV(ARMBAND_FORMAT_PIN_BIT);
  if (!jumpered) return ARMBAND_DEFAULT_FORMAT;
  return ARMBAND_DEFAULT_FORMAT == ARMBAND_FORMAT_FRAMED ? ARMBAND_FORMAT_PAPER : ARMBAND_FORMAT_FRAMED;
}

static void apply_packet(const uint8_t motors[HAPTEL_ARMBAND_N_MOTORS], uint32_t packet_us) {
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    motors_set_locked(motors);
    link_timeout_arm_locked(packet_us);
  }
}

int main(void) {
  static armband_parser parser;
  uint8_t motors[HAPTEL_ARMBAND_N_MOTORS];

  motors_init();
  armband_parser_init(&parser, read_format_jumper());
  clock_init();
  uart_rx_init();
  /* The loop wakes at least every 1 ms (clock tick), so 120 ms without a pass means it is stuck; the
   * reset that follows leaves every motor pin an input, i.e. off. */
  wdt_enable(WDTO_120MS);
  set_sleep_mode(SLEEP_MODE_IDLE);
  sei();

  for (;;) {
    uart_rx_entry e;
    wdt_reset();
    while (uart_rx_pop(&e)) {
      if (armband_parser_feed(&parser, e.byte, e.error, e.t_us, motors)) apply_packet(motors, parser.packet_us);
    }
    /* "now" is read with the queue seen empty in the same critical section, so every byte that arrived
     * before it has been fed: the paper idle rule is judged on complete information. */
    cli();
    if (!uart_rx_empty_locked()) {
      sei();
      continue;
    }
    const uint32_t now_us = clock_now_us_locked();
    sei();
    if (armband_parser_poll(&parser, now_us, motors)) apply_packet(motors, parser.packet_us);

    cli();
    if (uart_rx_empty_locked()) {
      sleep_enable();
      sei(); /* sei takes effect after the next instruction: no interrupt can slip in before sleeping */
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
