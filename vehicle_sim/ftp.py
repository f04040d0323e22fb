"""MAVFTP: every request is answered NAK (UnknownCommand), so clients fall back at once."""

from __future__ import annotations

import struct

from mission.framing import mavlink2

FTP_NAK = 129
FTP_ERR_UNKNOWN_COMMAND = 7
FTP_PAYLOAD_BYTES = 251


def ftp_nak(msg):
    """The FILE_TRANSFER_PROTOCOL answer to the request ``msg``."""
    payload = bytes(msg.payload)
    seq = struct.unpack_from("<H", payload, 0)[0] if len(payload) >= 2 else 0
    session = payload[2] if len(payload) > 2 else 0
    req_opcode = payload[3] if len(payload) > 3 else 0
    body = struct.pack("<HBBBBBBI", (seq + 1) & 0xFFFF, session, FTP_NAK, 1, req_opcode, 0, 0, 0)
    body += bytes([FTP_ERR_UNKNOWN_COMMAND])
    body = body.ljust(FTP_PAYLOAD_BYTES, b"\x00")
    return mavlink2.MAVLink_file_transfer_protocol_message(
        0, msg.get_srcSystem(), msg.get_srcComponent(), list(body))
