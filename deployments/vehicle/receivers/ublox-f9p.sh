#!/usr/bin/env bash
# Configures a u-blox ZED-F9P for hitch (docs/gps.md, "Receiver configuration") with ubxtool
# (Debian package gpsd-clients), straight over the serial line, saved to flash (layer 7 = RAM,
# BBR and flash). Usage: ublox-f9p.sh DEVICE [CURRENT_BAUD]
#   e.g. ublox-f9p.sh /dev/gps-tractor 38400   (38400 is the F9P's factory UART1 rate)
#
# Result on UART1 at 115200 baud: GGA and GST every 50 ms (20 Hz), RMC once a second, nothing
# else: 92 + 62 bytes an epoch, 20 epochs and one 76-byte RMC a second = 3156 B/s, 27 % of
# the 11520 B/s that 115200 baud 8N1 carries. The factory output (GGA, GLL, GSA, GSV, RMC, VTG)
# at 20 Hz would be about 30 kB/s: three times what the line carries.
# RTCM 3 corrections come in on UART2 (a radio modem, or an NTRIP client such as rtklib's
# str2str on a second serial port): hitch holds UART1 exclusively.
set -euo pipefail
device=${1:?usage: ublox-f9p.sh DEVICE [CURRENT_BAUD]}
baud=${2:-38400}
ubx() { ubxtool -P 27.12 -f "$device" -s "$baud" "$@"; }

# shellcheck disable=SC2054  # each element is one ITEM,VALUE pair for ubxtool -z
items=(
  # Navigation: 20 Hz, RTK fixed when it can (float otherwise), high-precision NMEA
  # (7 decimals of minutes, 1 mm; hitch accepts up to 128 characters a sentence).
  CFG-RATE-MEAS,50 CFG-RATE-NAV,1 CFG-NAVHPG-DGNSSMODE,3 CFG-NMEA-HIGHPREC,1
  # UART1 to hitch: NMEA only.
  CFG-UART1OUTPROT-NMEA,1 CFG-UART1OUTPROT-UBX,0 CFG-UART1OUTPROT-RTCM3X,0
  CFG-UART1INPROT-NMEA,0 CFG-UART1INPROT-UBX,1 CFG-UART1INPROT-RTCM3X,0
  CFG-MSGOUT-NMEA_ID_GGA_UART1,1 CFG-MSGOUT-NMEA_ID_GST_UART1,1 CFG-MSGOUT-NMEA_ID_RMC_UART1,20
  CFG-MSGOUT-NMEA_ID_GLL_UART1,0 CFG-MSGOUT-NMEA_ID_GSA_UART1,0 CFG-MSGOUT-NMEA_ID_GSV_UART1,0
  CFG-MSGOUT-NMEA_ID_VTG_UART1,0
  # UART2: RTCM 3 corrections in.
  CFG-UART2-BAUDRATE,38400 CFG-UART2INPROT-RTCM3X,1 CFG-UART2INPROT-UBX,0 CFG-UART2INPROT-NMEA,0
  CFG-UART2OUTPROT-NMEA,0 CFG-UART2OUTPROT-UBX,0
  # USB: nothing unasked (a laptop with u-center can still ask).
  CFG-USBOUTPROT-NMEA,0
)
for item in "${items[@]}"; do ubx -z "$item,7"; done
# The baud rate last: the receiver answers at the new rate from here on.
ubx -z CFG-UART1-BAUDRATE,115200,7
echo "ublox-f9p.sh: $device configured; check with: hitch doctor --deployment /etc/hitch/vehicle.yaml"
