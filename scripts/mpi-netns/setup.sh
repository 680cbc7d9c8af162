#!/usr/bin/env bash
# Two network namespaces joined by a veth pair: 10.77.0.1 (sphdem-a), 10.77.0.2 (sphdem-b).
set -e
for n in a b; do ip netns add sphdem-$n 2>/dev/null || true; done
ip link add sphdem-va type veth peer name sphdem-vb 2>/dev/null || true
ip link set sphdem-va netns sphdem-a 2>/dev/null || true
ip link set sphdem-vb netns sphdem-b 2>/dev/null || true
ip -n sphdem-a addr add 10.77.0.1/24 dev sphdem-va 2>/dev/null || true
ip -n sphdem-b addr add 10.77.0.2/24 dev sphdem-vb 2>/dev/null || true
for n in a b; do ip -n sphdem-$n link set lo up; ip -n sphdem-$n link set sphdem-v$n up; done
ip netns exec sphdem-a ping -c1 -W1 10.77.0.2 > /dev/null && echo "veth up"
