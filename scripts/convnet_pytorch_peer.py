#!/usr/bin/python3
"""PyTorch peer of handpose's ConvNet (a benchmark, not part of CI).

Builds the same network in PyTorch (per bank: [Conv2d, ReLU, MaxPool2d] per stage; the banks'
outputs flattened and concatenated; Linear + ReLU ...; Linear; where the architecture has a head,
1 x 1 Conv2d layers over the banks' stacked maps, upsampled bilinearly and added), loads the weights that
benchmarks/convnet_parity_dump wrote in handpose's convnet model format (read here directly:
docs/formats.md), and in one run

  1. checks parity on a fixed batch: the heat maps and the gradient of the L2 loss (mean square
     error, as ours) w.r.t. every parameter must equal ours within --tolerance (relative: the
     largest absolute difference over the largest absolute value of our tensor);
  2. times both (unless --skip-timing): batch-1 inference and training throughput at batch 64
     (forward, backward, SGD with momentum 0.9, lr 0.2, weight decay 0.0005), with
     torch.set_num_threads(--threads), and prints the ratios.

Run it with the system Python that has python3-torch (Debian 12: /usr/bin/python3):
  /usr/bin/python3 scripts/convnet_pytorch_peer.py --helper build/benchmarks/convnet_parity_dump
Exit status: 0 when parity holds, 1 when it fails, 2 on bad usage.
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np
import torch


def read_convnet_file(path):
    """Returns (metadata, [numpy float32 tensors]) of a handpose convnet model file."""
    with open(path, "rb") as f:
        data = f.read()
    first = data.index(b"\n")
    second = data.index(b"\n", first + 1)
    kind = data[:first].decode().split()
    if kind[:2] != ["handpose", "convnet"]:
        raise SystemExit(f"{path}: not a handpose convnet file ({data[:first]!r})")
    metadata = json.loads(data[first + 1:second])
    offset = second + 1
    (size,) = struct.unpack_from("<Q", data, offset)
    offset += 8
    payload = data[offset:offset + size]
    (crc,) = struct.unpack_from("<I", data, offset + size)
    if zlib.crc32(payload) != crc:
        raise SystemExit(f"{path}: checksum mismatch")
    tensors, at = [], 0
    for info in metadata["tensors"]:
        (count,) = struct.unpack_from("<Q", payload, at)
        at += 8
        if count != info["size"]:
            raise SystemExit(f"{path}: {info['name']} holds {count} values, metadata says {info['size']}")
        tensors.append(np.frombuffer(payload, dtype="<f4", count=count, offset=at).copy())
        at += 4 * count
    return metadata, tensors


class Network(torch.nn.Module):
    def __init__(self, arch):
        super().__init__()
        self.arch = arch
        self.banks = torch.nn.ModuleList()
        concat = 0
        for bank in arch["banks"]:
            layers, channels, side = [], 1, bank["input"]
            for stage in bank["stages"]:
                layers.append(torch.nn.Conv2d(channels, stage["maps"], stage["filter"]))
                layers.append(torch.nn.ReLU())
                side = side - stage["filter"] + 1
                if stage["pool"] > 1:
                    layers.append(torch.nn.MaxPool2d(stage["pool"]))
                    side //= stage["pool"]
                channels = stage["maps"]
            self.banks.append(torch.nn.Sequential(*layers))
            concat += channels * side * side
        head_channels = sum(b["stages"][-1]["maps"] for b in arch["banks"])
        self.fc = torch.nn.ModuleList()
        for size in arch["fc"]:
            self.fc.append(torch.nn.Linear(concat, size))
            concat = size
        # The convolutional head (network_architecture.h): 1 x 1 convolutions over the banks' last
        # maps stacked as channels, upsampled bilinearly (align_corners=False) and added.
        self.head = torch.nn.ModuleList()
        for size in arch.get("head", []):
            self.head.append(torch.nn.Conv2d(head_channels, size, 1))
            head_channels = size

    def forward(self, inputs):
        maps = [bank(i) for bank, i in zip(self.banks, inputs)]
        x = torch.cat([m.flatten(1) for m in maps], dim=1)
        for layer_index, layer in enumerate(self.fc):
            x = layer(x)
            if layer_index + 1 < len(self.fc):
                x = torch.relu(x)
        if len(self.head):
            h = torch.cat(maps, dim=1)
            for layer_index, layer in enumerate(self.head):
                h = layer(h)
                if layer_index + 1 < len(self.head):
                    h = torch.relu(h)
            side = self.arch["heatmap_size"]
            h = torch.nn.functional.interpolate(h, size=(side, side), mode="bilinear", align_corners=False)
            x = x + h.flatten(1)
        return x

    def ordered_parameters(self):
        """Parameters in handpose's order (per bank, per stage: weights, bias; per FC, then per head layer: weights, bias)."""
        ordered = []
        for bank in self.banks:
            for layer in bank:
                if isinstance(layer, torch.nn.Conv2d):
                    ordered += [layer.weight, layer.bias]
        for layer in self.fc:
            ordered += [layer.weight, layer.bias]
        for layer in self.head:
            ordered += [layer.weight, layer.bias]
        return ordered

    def load(self, tensors):
        with torch.no_grad():
            for parameter, values in zip(self.ordered_parameters(), tensors, strict=True):
                parameter.copy_(torch.from_numpy(values).reshape(parameter.shape))


def read_floats(path, shape):
    return torch.from_numpy(np.fromfile(path, dtype="<f4").reshape(shape))


def relative_difference(ours, theirs):
    scale = float(np.max(np.abs(ours)))
    return float(np.max(np.abs(ours - theirs))) / max(scale, 1e-30)


def check_parity(helper, arch, batch, seed, tolerance, work):
    subprocess.run([helper, "--out", work, "--arch", arch, "--batch", str(batch), "--seed", str(seed)],
                   check=True, stdout=subprocess.DEVNULL)
    metadata, tensors = read_convnet_file(os.path.join(work, "model.bin"))
    manifest = json.load(open(os.path.join(work, "manifest.json")))
    net = Network(metadata["architecture"])
    net.load(tensors)
    inputs = [read_floats(os.path.join(work, f"input_{b}.f32"), (batch, 1, side, side))
              for b, side in enumerate(manifest["bank_inputs"])]
    targets = read_floats(os.path.join(work, "targets.f32"), (batch, manifest["outputs"]))
    ours_out = np.fromfile(os.path.join(work, "outputs.f32"), dtype="<f4")
    ours_grad = np.fromfile(os.path.join(work, "gradients.f32"), dtype="<f4")
    output = net(inputs)
    loss = torch.nn.functional.mse_loss(output, targets)
    loss.backward()
    worst = relative_difference(ours_out, output.detach().numpy().ravel())
    print(f"parity ({arch}, batch {batch}): loss ours {manifest['loss']:.8g}, PyTorch {loss.item():.8g}")
    print(f"  outputs: relative difference {worst:.2e}")
    at = 0
    for info, parameter in zip(metadata["tensors"], net.ordered_parameters(), strict=True):
        ours = ours_grad[at:at + info["size"]]
        at += info["size"]
        difference = relative_difference(ours, parameter.grad.numpy().ravel())
        print(f"  d loss / d {info['name']:<22} relative difference {difference:.2e}")
        worst = max(worst, difference)
    if at != ours_grad.size:
        raise SystemExit(f"gradients.f32 holds {ours_grad.size} values, the tensors {at}")
    ok = worst <= tolerance
    print(f"parity {'holds' if ok else 'FAILS'}: worst relative difference {worst:.2e} (tolerance {tolerance:g})")
    return ok


def median_seconds(function, repeats, warmup=3):
    for _ in range(warmup):
        function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    times.sort()
    return times[len(times) // 2]


def time_both(helper, arch_name, threads, repeats):
    torch.set_num_threads(threads)
    ours = json.loads(subprocess.run([helper, "--time", "--arch", arch_name, "--threads", str(threads),
                                      "--repeats", str(repeats)], check=True, capture_output=True,
                                     text=True).stdout)
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([helper, "--out", work, "--arch", arch_name, "--batch", "1"], check=True,
                       stdout=subprocess.DEVNULL)
        metadata, tensors = read_convnet_file(os.path.join(work, "model.bin"))
    net = Network(metadata["architecture"])
    net.load(tensors)
    sides = [bank["input"] for bank in metadata["architecture"]["banks"]]
    single = [torch.randn(1, 1, s, s) for s in sides]
    with torch.no_grad():
        inference = median_seconds(lambda: net(single), repeats)
    batch = [torch.randn(64, 1, s, s) for s in sides]
    targets = torch.rand(64, metadata["architecture"]["fc"][-1])
    optimizer = torch.optim.SGD(net.parameters(), lr=0.2, momentum=0.9, weight_decay=0.0005)

    def step():
        optimizer.zero_grad()
        torch.nn.functional.mse_loss(net(batch), targets).backward()
        optimizer.step()

    training = median_seconds(step, max(3, repeats // 4), warmup=1)
    torch_ms, torch_ips = 1000 * inference, 64 / training
    print(f"\ntiming ({arch_name}, {threads} threads, torch {torch.__version__}, median of {repeats}):")
    print(f"{'measurement':<34}{'handpose':>12}{'PyTorch':>12}{'ratio':>9}")
    for label, key in (("batch-1 inference fp32 (ms)", "inference_fp32_ms"),
                       ("batch-1 inference bf16 (ms)", "inference_bf16_ms"),
                       ("batch-1 inference int8 (ms)", "inference_int8_ms")):
        print(f"{label:<34}{ours[key]:>12.2f}{torch_ms:>12.2f}{torch_ms / ours[key]:>8.2f}x")
    ips = ours["training_images_per_s"]
    print(f"{'training, batch 64 (images/s)':<34}{ips:>12.1f}{torch_ips:>12.1f}{ips / torch_ips:>8.2f}x")
    print(json.dumps({"handpose": ours, "pytorch": {"inference_ms": torch_ms, "training_images_per_s": torch_ips},
                      "threads": threads}))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--helper", required=True, help="path of the built convnet_parity_dump")
    parser.add_argument("--arch", default="paper", choices=["paper", "paper-head", "small", "small-head"], help="network of the parity check")
    parser.add_argument("--batch", type=int, default=4, help="batch of the parity check")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--tolerance", type=float, default=1e-4)
    parser.add_argument("--threads", type=int, default=2, help="torch.set_num_threads and our thread count")
    parser.add_argument("--repeats", type=int, default=20, help="timed repetitions (median)")
    parser.add_argument("--skip-timing", action="store_true", help="parity only")
    args = parser.parse_args()
    if not os.access(args.helper, os.X_OK):
        print(f"{args.helper}: not an executable (build the convnet_parity_dump target)", file=sys.stderr)
        return 2
    torch.manual_seed(args.seed)
    with tempfile.TemporaryDirectory() as work:
        ok = check_parity(args.helper, args.arch, args.batch, args.seed, args.tolerance, work)
    if not args.skip_timing:
        time_both(args.helper, "paper", args.threads, args.repeats)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
