#!/usr/bin/env bash
# DDS-Security keystore of a flock swarm (docs/security.md), laid out as ROS 2's SROS2 keystore:
#   DIR/public/{identity_ca,permissions_ca}.cert.pem       the two CAs' certificates
#   DIR/public/identity_crl.pem                            the identity CA's revocation list (CRL)
#   DIR/private/{identity_ca,permissions_ca}.key.pem       the two CAs' keys (0600; keep them off the drones)
#   DIR/private/identity_ca.{index.txt,crlnumber}          the identity CA's database (openssl ca): what is revoked
#   DIR/enclaves/governance.{xml,p7s}                      the swarm's governance, signed by the permissions CA
#   DIR/enclaves/NAME/{cert.pem,key.pem,governance.p7s,permissions.p7s,permissions.xml,
#                      identity_ca.cert.pem,permissions_ca.cert.pem,identity_crl.pem}   one process's identity and permissions
# Usage:
#   keystore.sh create DIR [--days N]                      the CAs, an empty CRL and the signed governance
#   keystore.sh enclave DIR NAME ROLE [--id N] [--days N]  one process: ROLE is agent (needs --id N, 2..254),
#                                                          leader (--id, default 1), sim, mocap-bridge,
#                                                          tello-bridge or operator (flock-ctl, flock-swarm's monitor);
#                                                          again after a revoke: a new key and certificate for NAME
#   keystore.sh revoke DIR NAME                            puts NAME's certificate on the CRL and copies the CRL
#                                                          into every enclave (copy it to every host, restart there)
# Then start the process with --security DIR/enclaves/NAME. openssl only. Exit 2 on bad arguments.
set -euo pipefail
umask 077

header() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"; }
usage() {  # usage [CODE]: the header above, on stderr unless CODE is 0
  if [ "${1:-2}" -eq 0 ]; then header; exit 0; fi
  header >&2
  exit 2
}
die() { echo "keystore.sh: $1" >&2; exit "${2:-1}"; }
bad() { die "$1" 2; }

command -v openssl > /dev/null || die "openssl is not installed (Debian: apt-get install openssl)"

# The governance template: beside the installed data (share/flock/dds/security, which is also the
# build tree's layout) or in the source tree (config/dds/security).
governance_template() {
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  for f in "${FLOCK_DATA_DIR:+$FLOCK_DATA_DIR/dds/security/governance.xml}" "$here/../dds/security/governance.xml" \
           "$here/../config/dds/security/governance.xml"; do
    [ -n "$f" ] && [ -f "$f" ] && { echo "$f"; return; }
  done
  die "cannot find dds/security/governance.xml (looked beside $here; set FLOCK_DATA_DIR)"
}

days_option() {  # parses [--days N] [--id N] from "$@" into DAYS and ID
  DAYS=365
  ID=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --days) [ $# -ge 2 ] || bad "--days needs a value"; DAYS="$2"; shift 2 ;;
      --id) [ $# -ge 2 ] || bad "--id needs a value"; ID="$2"; shift 2 ;;
      *) bad "unknown option '$1'" ;;
    esac
  done
  [[ "$DAYS" =~ ^[1-9][0-9]{0,4}$ ]] || bad "--days '$DAYS' must be a whole number of days, 1..99999"
}

new_key() {  # new_key FILE: an ECDSA P-256 private key (Fast DDS: ECDSA-SHA256), mode 0600
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null
  chmod 600 "$1"
}

new_ca() {  # new_ca NAME SUBJECT (digitalSignature: Fast DDS 2.9 checks the S/MIME signer's key usage)
  new_key "$DIR/private/$1.key.pem"
  openssl req -x509 -new -sha256 -key "$DIR/private/$1.key.pem" -subj "$2" -days $((DAYS * 10)) \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$DIR/public/$1.cert.pem" 2> /dev/null
  chmod 644 "$DIR/public/$1.cert.pem"
}

sign() {  # sign IN.xml OUT.p7s: S/MIME, signed by the permissions CA
  openssl smime -sign -text -in "$1" -out "$2" -signer "$DIR/public/permissions_ca.cert.pem" \
    -inkey "$DIR/private/permissions_ca.key.pem"
  chmod 644 "$2"
}

require_keystore() {  # require_keystore: DIR holds a keystore with its identity CA's key
  [ -f "$DIR/public/identity_ca.cert.pem" ] && [ -f "$DIR/private/identity_ca.key.pem" ] ||
    bad "'$DIR' is not a keystore (no public/identity_ca.cert.pem or private/identity_ca.key.pem): run 'keystore.sh create $DIR' first"
}

check_name() {  # check_name NAME: an enclave name
  [[ "$1" =~ ^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$ ]] || bad "enclave name '$1': letters, digits, '_', '.', '-' only"
}

# The identity CA's revocation list. Its database (what `openssl ca -revoke` marks) is
# private/identity_ca.index.txt; the CRL it signs is public/identity_crl.pem, with a copy in every
# enclave: Fast DDS reads dds.sec.auth.builtin.PKI-DH.identity_crl when a participant starts and
# refuses the certificates on it, its own included. The CRL is valid until the identity CA expires
# (so it never has to be re-issued to stay valid) and from a day before it is made (clock skew
# between hosts, as the permissions' not_before).
ca_config() {  # ca_config FILE: an `openssl ca` configuration for the identity CA's database
  {
    echo "[ca]"
    echo "default_ca = identity_ca"
    echo "[identity_ca]"
    echo "database = $DIR/private/identity_ca.index.txt"
    echo "crlnumber = $DIR/private/identity_ca.crlnumber"
    echo "certificate = $DIR/public/identity_ca.cert.pem"
    echo "private_key = $DIR/private/identity_ca.key.pem"
    echo "default_md = sha256"
    echo "unique_subject = no"
  } > "$1"
}

ca() {  # ca ARGS...: openssl ca on the identity CA's database; its output goes to stderr only on failure
  local cnf out
  cnf="$(mktemp "$DIR/private/ca.XXXXXX.cnf")"
  ca_config "$cnf"
  if ! out="$(openssl ca -config "$cnf" -batch "$@" 2>&1)"; then
    rm -f "$cnf"
    echo "$out" >&2
    die "openssl ca $1 failed (above)"
  fi
  rm -f "$cnf"
}

utc_stamp() {  # utc_stamp DATE: DATE (date -d syntax) as YYYYMMDDHHMMSSZ, the form openssl ca takes
  date -u -d "$1" +%Y%m%d%H%M%SZ
}

publish_crl() {  # publish_crl: signs the CRL and copies it into public/ and into every enclave
  local ca_end tmp e
  ca_end="$(openssl x509 -in "$DIR/public/identity_ca.cert.pem" -noout -enddate | sed 's/^notAfter=//')"
  tmp="$(mktemp "$DIR/public/identity_crl.XXXXXX")"
  ca -gencrl -crl_lastupdate "$(utc_stamp "-1 day")" -crl_nextupdate "$(utc_stamp "$ca_end")" -out "$tmp"
  chmod 644 "$tmp"
  mv -f "$tmp" "$DIR/public/identity_crl.pem"
  for e in "$DIR"/enclaves/*/; do
    [ -f "$e/cert.pem" ] || continue
    cp "$DIR/public/identity_crl.pem" "$e/identity_crl.pem.new"
    mv -f "$e/identity_crl.pem.new" "$e/identity_crl.pem"
  done
}

ensure_crl() {  # ensure_crl: the CA database and an (empty) CRL, also in a keystore made before revocation existed
  [ -f "$DIR/private/identity_ca.index.txt" ] || : > "$DIR/private/identity_ca.index.txt"
  [ -f "$DIR/private/identity_ca.crlnumber" ] || echo 01 > "$DIR/private/identity_ca.crlnumber"
  [ -f "$DIR/public/identity_crl.pem" ] || publish_crl
}

serial_of() {  # serial_of CERT: its serial number as the CA database writes it (upper-case hex)
  openssl x509 -in "$1" -noout -serial | sed 's/^serial=//'
}

revoked_on() {  # revoked_on SERIAL: when the CA database revoked SERIAL (YYYY-MM-DD HH:MM:SS UTC), or nothing
  awk -F '\t' -v serial="$1" '$1 == "R" && $4 == serial {
    t = $3; printf "20%s-%s-%s %s:%s:%s UTC\n", substr(t, 1, 2), substr(t, 3, 2), substr(t, 5, 2), substr(t, 7, 2),
                   substr(t, 9, 2), substr(t, 11, 2); exit }' "$DIR/private/identity_ca.index.txt"
}

cmd_create() {
  [ $# -ge 1 ] || usage
  DIR="$1"; shift
  days_option "$@"
  [ -z "$ID" ] || bad "create takes no --id"
  [ ! -e "$DIR/public/identity_ca.cert.pem" ] || bad "'$DIR' already holds a keystore (public/identity_ca.cert.pem)"
  mkdir -p "$DIR/public" "$DIR/private" "$DIR/enclaves"
  chmod 700 "$DIR/private"
  new_ca identity_ca "/CN=flock identity CA/O=flock"
  new_ca permissions_ca "/CN=flock permissions CA/O=flock"
  cp "$(governance_template)" "$DIR/enclaves/governance.xml"
  chmod 644 "$DIR/enclaves/governance.xml"
  sign "$DIR/enclaves/governance.xml" "$DIR/enclaves/governance.p7s"
  ensure_crl
  echo "keystore.sh: keystore in $DIR (identity CA, permissions CA, empty CRL, signed governance)"
}

# The role table (docs/security.md): what each role may publish and subscribe to. Agents and the
# leader also publish in their vehicle's partition "@v<N>", which only their own permissions grant:
# readers accept a state or velocity_command for vehicle N only from a writer in "@v<N>".
role_topics() {  # role_topics ROLE: sets PUB and SUB (space-separated topic names)
  case "$1" in
    agent | leader) PUB="state velocity_command"; SUB="pose airframe_pose state mission_command" ;;
    sim) PUB="pose airframe_pose vehicle_status velocity_command"; SUB="velocity_command mission_command" ;;
    mocap-bridge) PUB="pose airframe_pose"; SUB="" ;;
    tello-bridge) PUB="vehicle_status"; SUB="pose velocity_command mission_command" ;;
    operator) PUB="mission_command metrics"
      SUB="pose state velocity_command mission_command metrics vehicle_status" ;;
    *) bad "unknown role '$1' (agent, leader, sim, mocap-bridge, tello-bridge, operator)" ;;
  esac
}

criteria() {  # criteria ELEMENT "TOPICS" PARTITION...: one <publish>/<subscribe> block
  local element="$1" topics="$2" t p
  shift 2
  [ -n "$topics" ] || return 0
  echo "        <$element>"
  echo "          <topics>"
  for t in $topics; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions>"
  for p in "$@"; do echo "            <partition>$p</partition>"; done
  echo "          </partitions>"
  echo "        </$element>"
}

cmd_enclave() {
  [ $# -ge 3 ] || usage
  DIR="$1" NAME="$2" ROLE="$3"
  shift 3
  days_option "$@"
  require_keystore
  check_name "$NAME"
  role_topics "$ROLE"
  case "$ROLE" in
    agent) [ -n "$ID" ] || bad "role agent needs --id N (its vehicle id)" ;;
    leader) ID="${ID:-1}" ;;
    *) [ -z "$ID" ] || bad "role $ROLE takes no --id (only agent and leader own a vehicle id)" ;;
  esac
  if [ -n "$ID" ]; then
    [[ "$ID" =~ ^[1-9][0-9]{0,2}$ ]] && [ "$ID" -le 254 ] || bad "--id '$ID' must be a vehicle id in 1..254"
  fi
  local E="$DIR/enclaves/$NAME" rekey=""
  ensure_crl
  if [ -e "$E/cert.pem" ]; then
    # Re-keying: only a revoked enclave is replaced, with a new key and a new certificate (a new
    # serial; the old one stays on the CRL).
    [ -n "$(revoked_on "$(serial_of "$E/cert.pem")")" ] ||
      bad "enclave '$E' exists already and its certificate is not revoked (to replace it: keystore.sh revoke $DIR $NAME, then this again)"
    rekey=" (re-keyed: new key and certificate; the revoked one stays on the CRL)"
  fi
  mkdir -p "$E"
  chmod 755 "$E"
  local subject="/CN=$NAME/OU=$ROLE${ID:+ $ID}/O=flock"
  new_key "$E/key.pem"
  openssl req -new -sha256 -key "$E/key.pem" -subj "$subject" -out "$E/cert.csr" 2> /dev/null
  openssl x509 -req -sha256 -in "$E/cert.csr" -CA "$DIR/public/identity_ca.cert.pem" \
    -CAkey "$DIR/private/identity_ca.key.pem" -set_serial "0x$(openssl rand -hex 16)" -days "$DAYS" \
    -out "$E/cert.pem" 2> /dev/null
  rm -f "$E/cert.csr"
  chmod 644 "$E/cert.pem"
  cp "$DIR/public/identity_ca.cert.pem" "$DIR/public/permissions_ca.cert.pem" "$DIR/enclaves/governance.p7s" \
    "$DIR/public/identity_crl.pem" "$E/"
  chmod 644 "$E/identity_ca.cert.pem" "$E/permissions_ca.cert.pem" "$E/governance.p7s" "$E/identity_crl.pem"

  local rfc2253 not_before not_after swarm="[!@]*"
  rfc2253="$(openssl x509 -in "$E/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject= *//')"
  not_before="$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)"  # a day of clock skew between hosts
  not_after="$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<!-- $NAME: role $ROLE${ID:+, vehicle $ID} (scripts/keystore.sh, docs/security.md) -->"
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"$NAME\">"
    echo "      <subject_name>$rfc2253</subject_name>"
    echo "      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>"
    echo '      <allow_rule>'
    echo '        <domains><id_range><min>0</min><max>232</max></id_range></domains>'
    # '[!@]*' is any swarm partition ('@' starts only the vehicle partitions: --swarm cannot)
    if [ -n "$ID" ]; then criteria publish "$PUB" "$swarm" "@v$ID"; else criteria publish "$PUB" "$swarm"; fi
    criteria subscribe "$SUB" "$swarm"
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$E/permissions.xml"
  chmod 644 "$E/permissions.xml"
  sign "$E/permissions.xml" "$E/permissions.p7s"
  echo "keystore.sh: enclave $E (role $ROLE${ID:+, vehicle $ID})$rekey; start the process with --security $E"
}

cmd_revoke() {
  [ $# -eq 2 ] || usage
  DIR="$1" NAME="$2"
  require_keystore
  check_name "$NAME"
  local E="$DIR/enclaves/$NAME" serial when names
  if [ ! -f "$E/cert.pem" ]; then
    names="$(for e in "$DIR"/enclaves/*/cert.pem; do [ -f "$e" ] && basename "$(dirname "$e")"; done | paste -sd ' ')"
    bad "no enclave '$NAME' in '$DIR' (no $E/cert.pem; its enclaves: ${names:-none})"
  fi
  openssl verify -no_check_time -CAfile "$DIR/public/identity_ca.cert.pem" "$E/cert.pem" > /dev/null 2>&1 ||
    bad "'$E/cert.pem' is not signed by the identity CA of '$DIR': not this keystore's to revoke"
  ensure_crl
  serial="$(serial_of "$E/cert.pem")"
  when="$(revoked_on "$serial")"
  [ -z "$when" ] ||
    bad "enclave '$NAME' is revoked already (certificate serial $serial, revoked $when); to re-key it: keystore.sh enclave $DIR $NAME ROLE ..."
  ca -revoke "$E/cert.pem"
  publish_crl
  echo "keystore.sh: revoked enclave $NAME (certificate serial $serial): $DIR/public/identity_crl.pem now lists" \
    "$(awk -F '\t' '$1 == "R"' "$DIR/private/identity_ca.index.txt" | wc -l) certificate(s) and is copied into every" \
    "enclave of $DIR/enclaves. Copy it to every host and restart the processes there: a process reads it when it starts."
}

[ $# -ge 1 ] || usage
case "$1" in
  create) shift; cmd_create "$@" ;;
  enclave) shift; cmd_enclave "$@" ;;
  revoke) shift; cmd_revoke "$@" ;;
  -h | --help | help) usage 0 ;;
  *) bad "unknown command '$1' (create, enclave, revoke)" ;;
esac
