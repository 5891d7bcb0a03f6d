// The keyboard clutch: hold semantics over key auto-repeat, toggle semantics, and that a real terminal
// (a pseudo-terminal on stdin) is put in raw mode and restored.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include "loop/terminal_clutch.hpp"

using haptel::loop::TerminalClutch;

TEST(TerminalClutch, HoldFollowsAutoRepeatAndReleasesAfterTheTimeout) {
  TerminalClutch dut(' ', TerminalClutch::Mode::Hold, 0.6);
  const int64_t ms = 1000000;
  EXPECT_FALSE(dut.engaged_at(0));
  dut.on_byte(' ', 1000 * ms);
  EXPECT_TRUE(dut.engaged_at(1000 * ms));
  EXPECT_TRUE(dut.engaged_at(1550 * ms));  // inside the initial repeat delay
  dut.on_byte(' ', 1500 * ms);             // auto-repeat
  dut.on_byte(' ', 1533 * ms);
  EXPECT_TRUE(dut.engaged_at(2100 * ms));
  EXPECT_FALSE(dut.engaged_at(2140 * ms));  // 607 ms after the last repeat
  dut.on_byte('x', 2200 * ms);              // another key does nothing
  EXPECT_FALSE(dut.engaged_at(2200 * ms));
}

TEST(TerminalClutch, ToggleFlipsOnEachPress) {
  TerminalClutch dut('c', TerminalClutch::Mode::Toggle, 0.6);
  EXPECT_FALSE(dut.engaged_at(0));
  dut.on_byte('c', 1);
  EXPECT_TRUE(dut.engaged_at(10'000'000'000));
  dut.on_byte('c', 2);
  EXPECT_FALSE(dut.engaged_at(3));
}

TEST(TerminalClutch, RawModeOnAPseudoTerminalIsRestored) {
  int master = -1, slave = -1;
  ASSERT_EQ(openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    dup2(slave, STDIN_FILENO);
    termios before{}, during{}, after{};
    tcgetattr(STDIN_FILENO, &before);
    int ok = (before.c_lflag & ICANON) ? 1 : 0;
    {
      TerminalClutch dut(' ', TerminalClutch::Mode::Hold, 0.6);
      tcgetattr(STDIN_FILENO, &during);
      ok &= dut.active() ? 1 : 0;
      ok &= (during.c_lflag & (ICANON | ECHO)) == 0 ? 1 : 0;
      ok &= (during.c_lflag & ISIG) ? 1 : 0;  // Ctrl-C still interrupts
    }
    tcgetattr(STDIN_FILENO, &after);
    ok &= (after.c_lflag == before.c_lflag) ? 1 : 0;
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  close(master);
  close(slave);
}
