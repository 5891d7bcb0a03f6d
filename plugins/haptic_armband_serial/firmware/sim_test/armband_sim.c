#include "armband_sim.h"

#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_elf.h>
#include <sim_interrupts.h>
#include <sim_io.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* USART0 receive-complete vector of the ATmega328P (avr-libc: USART_RX_vect_num). */
#define USART_RX_VECTOR 18

/* Motor pins in wire order m1..m4 (firmware/src/board.h). */
static const struct {
  char port;
  int bit;
} k_motor_pins[ARMBAND_SIM_N_MOTORS] = {{'D', 6}, {'D', 5}, {'B', 3}, {'D', 3}};

static void on_pin_change(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  const armband_pin_hook* hook = (const armband_pin_hook*)param;
  armband_sim* s = hook->sim;
  armband_pin_trace* p = &s->pins[hook->motor];
  const uint64_t now = s->avr->cycle;
  const int level = (int)(value & 1u); /* timer outputs may carry AVR_IOPORT_OUTPUT in the upper bits */
  if (level == p->level) return;
  if (p->level) p->high_cycles += now - p->since;
  p->since = now;
  p->level = level;
  p->last_change = now;
  if (level) {
    if (p->rising_edges == 0) {
      p->first_rise = now;
      p->high_at_first_rise = p->high_cycles;
    }
    ++p->rising_edges;
    p->last_rise = now;
    p->high_at_last_rise = p->high_cycles;
  } else {
    ++p->falling_edges;
  }
}

static void on_rx_interrupt(struct avr_irq_t* irq, uint32_t value, void* param) {
  (void)irq;
  armband_sim* s = (armband_sim*)param;
  if (!value) return; /* raised with 1 when the vector becomes pending, 0 when it is cleared */
  ++s->rx_bytes_arrived;
  s->last_rx_arrival = s->avr->cycle;
}

/* simavr's default sleep callback usleep()s for the simulated sleep time; the tests want simulated time
 * only, as fast as the host can go. */
static void sleep_not(avr_t* avr, avr_cycle_count_t how_long) {
  (void)avr;
  (void)how_long;
}

/* simavr reports through one global logger, also before a core exists (the ELF loader's "Loaded ..."
 * lines). Keep errors, on stderr, and drop the chatter, including warnings such as "OCR written while the
 * timer is stopped", which is legal on the chip (clock.c sets OCR1A before starting Timer1). */
static void log_errors_only(avr_t* avr, const int level, const char* format, va_list ap) {
  (void)avr;
  if (level > LOG_ERROR) return;
  vfprintf(stderr, format, ap);
}

/* elf_read_firmware() mallocs the image and the symbol table; avr_load_firmware() copies what it needs. */
static void free_firmware_image(elf_firmware_t* fw) {
  free(fw->flash);
  free(fw->eeprom);
#if ELF_SYMBOLS
  for (uint32_t i = 0; i < fw->symbolcount; ++i) free(fw->symbol[i]);
  free(fw->symbol);
#endif
  memset(fw, 0, sizeof *fw);
}

int armband_sim_start(armband_sim* s, const char* elf_path, int format_pin_level, double boot_ms) {
  memset(s, 0, sizeof *s);
  avr_global_logger_set(log_errors_only);
  elf_firmware_t fw;
  memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(elf_path, &fw) != 0) {
    fprintf(stderr, "armband_sim: cannot read firmware ELF '%s'\n", elf_path);
    return -1;
  }
  s->avr = avr_make_mcu_by_name("atmega328p");
  if (!s->avr) {
    fprintf(stderr, "armband_sim: this simavr has no atmega328p core\n");
    return -1;
  }
  avr_init(s->avr);
  avr_load_firmware(s->avr, &fw);
  free_firmware_image(&fw);              /* the core keeps its own copy of flash and EEPROM */
  s->avr->frequency = ARMBAND_SIM_F_CPU; /* the Pro Mini's crystal; the ELF carries no simavr tags */
  s->avr->sleep = sleep_not;

  uint32_t uart_flags = 0; /* no stdio echo, no host sleep when the firmware polls an empty UART */
  avr_ioctl(s->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &uart_flags);

  for (int i = 0; i < ARMBAND_SIM_N_MOTORS; ++i) {
    s->hooks[i].sim = s;
    s->hooks[i].motor = i;
    avr_irq_t* pin = avr_io_getirq(s->avr, AVR_IOCTL_IOPORT_GETIRQ(k_motor_pins[i].port), k_motor_pins[i].bit);
    if (!pin) {
      fprintf(stderr, "armband_sim: no IRQ for pin P%c%d\n", k_motor_pins[i].port, k_motor_pins[i].bit);
      return -1;
    }
    avr_irq_register_notify(pin, on_pin_change, &s->hooks[i]);
  }
  avr_irq_t* rx = avr_get_interrupt_irq(s->avr, USART_RX_VECTOR);
  if (!rx) {
    fprintf(stderr, "armband_sim: no IRQ for the USART_RX vector\n");
    return -1;
  }
  avr_irq_register_notify(rx + AVR_INT_IRQ_PENDING, on_rx_interrupt, s);

  /* The format jumper: drive PC0 from outside, as a jumper to GND (0) or the pull-up of an open pin (1). */
  avr_ioport_external_t ext = {.name = 'C', .mask = 1u, .value = (unsigned)(format_pin_level ? 1u : 0u)};
  avr_ioctl(s->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL('C'), &ext);
  avr_raise_irq(avr_io_getirq(s->avr, AVR_IOCTL_IOPORT_GETIRQ('C'), 0), format_pin_level ? 1u : 0u);

  armband_sim_measure_begin(s);
  return armband_sim_run_ms(s, boot_ms);
}

void armband_sim_stop(armband_sim* s) {
  if (!s->avr) return;
  avr_terminate(s->avr); /* frees the core's memories and I/O modules, not the core itself */
  free(s->avr);
  s->avr = NULL;
}

int armband_sim_run_until_cycle(armband_sim* s, uint64_t cycle) {
  while (s->avr->cycle < cycle) {
    const int state = avr_run(s->avr);
    if (state == cpu_Done || state == cpu_Crashed || state == cpu_Stopped) {
      fprintf(stderr, "armband_sim: core stopped (state %d) at cycle %llu, pc 0x%x\n", state,
              (unsigned long long)s->avr->cycle, (unsigned)s->avr->pc);
      return -1;
    }
  }
  return 0;
}

int armband_sim_run_ms(armband_sim* s, double ms) {
  const uint64_t cycles = (uint64_t)(ms * (ARMBAND_SIM_F_CPU / 1000.0) + 0.5);
  return armband_sim_run_until_cycle(s, s->avr->cycle + cycles);
}

void armband_sim_send(armband_sim* s, const uint8_t* bytes, unsigned n) {
  avr_irq_t* in = avr_io_getirq(s->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  for (unsigned i = 0; i < n; ++i) avr_raise_irq(in, bytes[i]);
}

void armband_sim_measure_begin(armband_sim* s) {
  const uint64_t now = s->avr->cycle;
  s->window_start = now;
  for (int i = 0; i < ARMBAND_SIM_N_MOTORS; ++i) {
    armband_pin_trace* p = &s->pins[i];
    p->since = now;
    p->high_cycles = 0;
    p->rising_edges = 0;
    p->falling_edges = 0;
    p->first_rise = p->last_rise = 0;
    p->high_at_first_rise = p->high_at_last_rise = 0;
  }
}

double armband_sim_duty(const armband_sim* s, int motor, double* period_cycles) {
  const armband_pin_trace* p = &s->pins[motor];
  if (p->rising_edges < 2) {
    if (period_cycles) *period_cycles = 0.0;
    return (double)p->level;
  }
  const double span = (double)(p->last_rise - p->first_rise);
  if (period_cycles) *period_cycles = span / (double)(p->rising_edges - 1u);
  return (double)(p->high_at_last_rise - p->high_at_first_rise) / span;
}

uint32_t armband_sim_edges(const armband_sim* s, int motor) {
  return s->pins[motor].rising_edges + s->pins[motor].falling_edges;
}

uint8_t armband_sim_reg(const armband_sim* s, uint16_t data_addr) { return s->avr->data[data_addr]; }

double armband_sim_ms(const armband_sim* s, uint64_t cycles) {
  (void)s;
  return (double)cycles * 1000.0 / ARMBAND_SIM_F_CPU;
}
