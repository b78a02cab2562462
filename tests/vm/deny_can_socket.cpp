// deny_can_socket PROGRAM [ARGS...]: runs PROGRAM with socket(PF_CAN, ...) refused with EPERM by a seccomp
// filter, the way a security policy (SELinux, AppArmor, a container's seccomp profile) refuses it. The VM
// test uses it to check that the robot's processes report "permission denied" in one line and exit 2.
// Statically linked; x86-64 Linux only.

#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: deny_can_socket PROGRAM [ARGS...]\n");
    return 2;
  }
  sock_filter program[] = {
      // Only x86-64 system calls are judged; anything else is allowed through unchanged.
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, AUDIT_ARCH_X86_64, 0, 5),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_socket, 0, 3),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, args[0])),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, PF_CAN, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
  };
  sock_fprog prog{static_cast<unsigned short>(sizeof program / sizeof program[0]), program};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &prog) != 0) {
    std::fprintf(stderr, "deny_can_socket: cannot install the seccomp filter: %s\n", std::strerror(errno));
    return 3;
  }
  execvp(argv[1], argv + 1);
  std::fprintf(stderr, "deny_can_socket: cannot run %s: %s\n", argv[1], std::strerror(errno));
  return 127;
}
