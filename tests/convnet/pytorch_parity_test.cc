// Parity with PyTorch (scripts/convnet_pytorch_peer.py): the same network's heat maps and loss
// gradients, with and without a convolutional head, on a fixed batch agree with ours within 1e-4
// relative. Runs where the system Python imports torch (Debian's python3-torch); elsewhere (CI) it
// is skipped, saying so.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

constexpr const char* kPython = "/usr/bin/python3";

std::string RunCommand(const std::string& command, int& status) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    status = -1;
    return output;
  }
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  status = pclose(pipe);
  return output;
}

TEST(PyTorchParity, OutputsAndGradientsMatchTorch) {
  int status = 0;
  RunCommand(std::string(kPython) + " -c 'import torch'", status);
  if (status != 0) GTEST_SKIP() << kPython << " cannot import torch (apt-get install python3-torch to run this check)";
  for (const std::string arch : {"small", "small-head"}) {
    for (const char* batch : {"1", "3"}) {
      const std::string output = RunCommand(std::string(kPython) + " " + HANDPOSE_PEER_SCRIPT + " --helper " +
                                                HANDPOSE_PARITY_HELPER + " --arch " + arch + " --skip-timing --batch " +
                                                batch,
                                            status);
      EXPECT_EQ(status, 0) << arch << ": " << output;
      EXPECT_NE(output.find("parity holds"), std::string::npos) << arch << ": " << output;
    }
  }
}

}  // namespace
