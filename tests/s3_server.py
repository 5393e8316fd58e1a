"""A real S3-compatible HTTP server on localhost for the object-store tests: moto's server mode
(``moto[server]``, :class:`moto.server.ThreadedMotoServer`), with signature checking and IAM
policies switched on, so wrong credentials and missing permissions fail as on AWS.

:func:`start` serves a bucket and two users: ``writer`` (``s3:*``) and ``reader`` (get and list
only). cablespan is pointed at it the way a user points it at a real bucket: the standard AWS
environment variables (``AWS_ENDPOINT_URL``, ``AWS_ACCESS_KEY_ID``, …), see :meth:`S3Server.env`.
"""

from __future__ import annotations

import json
import logging
import socket
from dataclasses import dataclass, field

import boto3
import requests
from moto.server import ThreadedMotoServer

BUCKET = "cablespan-test"
REGION = "us-east-1"


@dataclass
class S3Server:
    endpoint: str
    bucket: str
    keys: dict[str, tuple[str, str]] = field(default_factory=dict)
    server: ThreadedMotoServer | None = None

    def env(self, user: str = "writer") -> dict[str, str]:
        """The environment that points boto/s3fs (and so cablespan) at this server as ``user``."""
        key, secret = self.keys[user]
        return {
            "AWS_ENDPOINT_URL": self.endpoint,
            "AWS_ACCESS_KEY_ID": key,
            "AWS_SECRET_ACCESS_KEY": secret,
            "AWS_DEFAULT_REGION": REGION,
        }

    def stop(self) -> None:
        if self.server is not None:
            self.server.stop()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start() -> S3Server:
    """Start the server on a free port, make the bucket and users, then require signatures."""
    logging.getLogger("werkzeug").setLevel(logging.ERROR)  # no line per request
    port = free_port()
    server = ThreadedMotoServer(ip_address="127.0.0.1", port=port, verbose=False)
    server.start()
    endpoint = f"http://127.0.0.1:{port}"
    out = S3Server(endpoint, BUCKET, server=server)
    # set-up requests run before authentication is switched on (any key is accepted then)
    setup = {"endpoint_url": endpoint, "region_name": REGION}
    setup |= {"aws_access_key_id": "setup", "aws_secret_access_key": "setup"}
    boto3.client("s3", **setup).create_bucket(Bucket=BUCKET)
    iam = boto3.client("iam", **setup)
    for user, actions in (("writer", ["s3:*"]), ("reader", ["s3:GetObject", "s3:ListBucket"])):
        iam.create_user(UserName=user)
        policy = {"Effect": "Allow", "Action": actions, "Resource": "*"}
        iam.put_user_policy(
            UserName=user,
            PolicyName=f"{user}-policy",
            PolicyDocument=json.dumps({"Version": "2012-10-17", "Statement": [policy]}),
        )
        made = iam.create_access_key(UserName=user)["AccessKey"]
        out.keys[user] = (made["AccessKeyId"], made["SecretAccessKey"])
    out.keys["stranger"] = ("AKIAIOSFODNN7NOTREAL", "not-a-secret")  # no such user
    # from now on every request is authenticated and authorised (moto's IAM emulation)
    requests.post(f"{endpoint}/moto-api/reset-auth", data=b"0", timeout=10).raise_for_status()
    return out
