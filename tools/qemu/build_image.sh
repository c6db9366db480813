#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tools/qemu/build_image.sh CACHE_DIR
#
# The cached build step of the qemu tests: Debian's own kernel (the package
# linux-image-amd64 depends on, version resolved with apt-cache), fetched with
# `apt-get download` and unpacked with `dpkg-deb -x` into CACHE_DIR (the
# host's /boot is never touched), and a small initramfs: busybox-static, the
# CAN modules (can, can-raw, can-dev, sja1000, kvaser_pci, vcan) and the 9p
# modules that mount the host's root read-only, on which the test programs
# (the project's binaries, iproute2's ip, can-utils, python3-can) run.
#
# Writes CACHE_DIR/vmlinuz, CACHE_DIR/initramfs.img and CACHE_DIR/kernel.version;
# does nothing when they are there for the resolved version.  Exit 1 with a
# message naming what is missing when the kernel package cannot be had.
set -euo pipefail

cache=${1:?usage: build_image.sh CACHE_DIR}
mkdir -p "$cache"
cache=$(cd "$cache" && pwd)
die() {
    printf 'qemu image: error: %s\n' "$*" >&2
    exit 1
}

command -v apt-cache >/dev/null || die "apt-cache not found: cannot resolve Debian's linux-image-amd64"
pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
[ -n "$pkg" ] || die "apt-cache cannot resolve linux-image-amd64 (no Debian package lists? run apt-get update)"
kver=${pkg#linux-image-}
here=$(dirname "${BASH_SOURCE[0]}")
stamp="$kver $(cat "$here/init.sh" "$here/build_image.sh" | md5sum | cut -c1-12)"

if [ -f "$cache/kernel.version" ] && [ "$(cat "$cache/kernel.version")" = "$stamp" ] &&
    [ -f "$cache/vmlinuz" ] && [ -f "$cache/initramfs.img" ]; then
    echo "qemu image: cached ($kver)"
    exit 0
fi

deb=$(ls "$cache"/"${pkg}"_*.deb 2>/dev/null | head -n 1 || true)
if [ -z "$deb" ]; then
    echo "qemu image: downloading $pkg"
    (cd "$cache" && apt-get download "$pkg" >"$cache/download.log" 2>&1) ||
        die "apt-get download $pkg failed (see $cache/download.log): the qemu tests need Debian's kernel package"
    deb=$(ls "$cache"/"${pkg}"_*.deb | head -n 1)
fi
rm -rf "$cache/kernel"
dpkg-deb -x "$deb" "$cache/kernel" || die "dpkg-deb -x $deb failed"
moddir=$cache/kernel/lib/modules/$kver
[ -d "$moddir" ] || die "$deb holds no modules for $kver"
depmod -b "$cache/kernel" "$kver" || die "depmod failed (package kmod)"

bb=/bin/busybox
# grep without -q reads the whole list: with pipefail, grep -q leaving early
# killed busybox with SIGPIPE now and then, and the check failed.
[ -x "$bb" ] && "$bb" --list | grep -x sh >/dev/null || die "busybox-static is needed (/bin/busybox)"

root=$cache/initramfs.d
rm -rf "$root"
mkdir -p "$root"/{bin,sbin,proc,sys,dev,host,job,lib/modules}
cp "$bb" "$root/bin/busybox"
for app in sh mount umount insmod mkdir cat echo poweroff sleep chroot ls; do
    ln -sf busybox "$root/bin/$app"
done

# The modules in dependency order (modules.dep lists a module's own
# dependencies after it; load them first).
wanted=(virtio virtio_ring virtio_pci netfs 9pnet 9pnet_virtio 9p can can-raw can-dev sja1000 kvaser_pci vcan)
order=()
add_module() {
    local name=$1 path dep
    path=$(awk -F: -v m="$name" '{n=$1; sub(/.*\//, "", n); sub(/\.ko(\.[a-z]+)?$/, "", n); gsub(/_/, "-", n); mm=m; gsub(/_/, "-", mm); if (n == mm) {print $1; exit}}' "$moddir/modules.dep")
    if [ -z "$path" ]; then
        # built into the kernel?
        grep -q "/${name//-/[-_]}.ko" "$moddir/modules.builtin" 2>/dev/null && return 0
        die "module $name not found in $kver"
    fi
    local p
    for p in "${order[@]:-}"; do [ "$p" = "$path" ] && return 0; done
    for dep in $(awk -F: -v p="$path" '$1 == p {print $2}' "$moddir/modules.dep"); do
        dep=${dep##*/}
        dep=${dep%%.ko*}
        add_module "$dep"
    done
    order+=("$path")
}
for m in "${wanted[@]}"; do add_module "$m"; done
: >"$root/lib/modules/order"
for p in "${order[@]}"; do
    f=${p##*/}
    case $f in
        *.ko) cp "$moddir/$p" "$root/lib/modules/$f" ;;
        *.ko.xz) xz -dc "$moddir/$p" >"$root/lib/modules/${f%.xz}"; f=${f%.xz} ;;
        *.ko.zst) zstd -dqc "$moddir/$p" >"$root/lib/modules/${f%.zst}"; f=${f%.zst} ;;
    esac
    echo "$f" >>"$root/lib/modules/order"
done
cp "$here/init.sh" "$root/init"
chmod +x "$root/init"
(cd "$root" && find . | cpio -o -H newc --quiet | gzip -1) >"$cache/initramfs.img.tmp"
mv "$cache/initramfs.img.tmp" "$cache/initramfs.img"
cp "$cache/kernel/boot/vmlinuz-$kver" "$cache/vmlinuz"
echo "$stamp" >"$cache/kernel.version"
echo "qemu image: built ($kver, ${#order[@]} modules)"
