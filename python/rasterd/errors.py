# SPDX-License-Identifier: MIT
"""The exceptions of the binding: RasterdError and its kinds.

Every one carries errno (the library's negative return made positive),
call (the method that met it), request (the number of the refused
request, 0 when the error is not a refusal), code (enum rd_refusal, 0 when
not a refusal) and message (the daemon's words for a refusal, else the
errno's text).

    RasterdError
        ConnectError        connecting or the handshake failed
        LibraryError        librasterd refused the call, nothing was queued
        WaitTimeout         a wait ran out of time (also a TimeoutError)
        FatalError          the connection is lost for good
            ConnectionLost  -ECONNRESET
            ProtocolError   -EPROTO
        RefusedError        the daemon refused a request (request > 0)
            UnknownRequest, MalformedRequest, InvalidValue, OverLimit,
            VersionRefused, StateRefused, DaemonOutOfMemory (by code)
"""
import errno as _errno
import os

from .constants import Refusal


class RasterdError(Exception):
    def __init__(self, err, call, request=0, code=0, message=None):
        self.errno = err
        self.call = call
        self.request = request
        self.code = code
        self.message = message if message is not None else os.strerror(err)
        super().__init__(self._text())

    def _text(self):
        return f"{self.call}: {self.message} ({_errno.errorcode.get(self.errno, self.errno)})"


class ConnectError(RasterdError):
    pass


class LibraryError(RasterdError):
    pass


class WaitTimeout(RasterdError, TimeoutError):
    pass


class FatalError(RasterdError):
    pass


class ConnectionLost(FatalError):
    pass


class ProtocolError(FatalError):
    pass


class RefusedError(RasterdError):
    def _text(self):
        try:
            reason = Refusal(self.code).name
        except ValueError:
            reason = str(self.code)
        return f"request {self.request} ({self.call}) refused, {reason}: {self.message}"


class UnknownRequest(RefusedError):
    pass


class MalformedRequest(RefusedError):
    pass


class InvalidValue(RefusedError):
    pass


class OverLimit(RefusedError):
    pass


class VersionRefused(RefusedError):
    pass


class StateRefused(RefusedError):
    pass


class DaemonOutOfMemory(RefusedError):
    pass


_BY_CODE = {
    Refusal.OPCODE: UnknownRequest, Refusal.SIZE: MalformedRequest,
    Refusal.VALUE: InvalidValue, Refusal.LIMIT: OverLimit,
    Refusal.VERSION: VersionRefused, Refusal.STATE: StateRefused,
    Refusal.NO_MEMORY: DaemonOutOfMemory,
}

# The errno rd_sync() gives each refusal (rasterd.h), for the round trips
# that report a refusal without its struct rd_error.
_CODE_BY_ERRNO = {
    _errno.EOPNOTSUPP: Refusal.OPCODE, _errno.EMSGSIZE: Refusal.SIZE,
    _errno.EINVAL: Refusal.VALUE, _errno.E2BIG: Refusal.LIMIT,
    _errno.EPROTONOSUPPORT: Refusal.VERSION, _errno.EBADFD: Refusal.STATE,
    _errno.ENOMEM: Refusal.NO_MEMORY,
}


def refused(err, call, request, code, message):
    """The RefusedError of a refusal reported with its struct rd_error."""
    return _BY_CODE.get(code, RefusedError)(err, call, request, code, message)


def refusal_from_errno(err, call, request):
    """The RefusedError of a round trip's refusal reported by errno alone."""
    code = _CODE_BY_ERRNO.get(err, 0)
    return _BY_CODE.get(code, RefusedError)(err, call, request, code,
                                            os.strerror(err))


def from_errno(err, call):
    """The error of a negative return that is no refusal."""
    if err == _errno.ECONNRESET:
        return ConnectionLost(err, call)
    if err == _errno.EPROTO:
        return ProtocolError(err, call)
    if err == _errno.ETIMEDOUT:
        return WaitTimeout(err, call)
    return LibraryError(err, call)
