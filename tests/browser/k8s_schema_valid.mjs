// Kubernetes objects against the API's schemas, offline: kubernetes-models (JSON schemas
// generated from the Kubernetes OpenAPI document, compiled with ajv) for the built-in kinds,
// @kubernetes-models/prometheus-operator (from the Operator's CRDs) for PodMonitor.
//   node tests/browser/k8s_schema_valid.mjs OBJECTS.json
// OBJECTS.json: [{"source": "overlays/cpu", "object": {...}}, ...]. Prints one line per object;
// exits 1 when any is invalid, or of a kind with no schema here (never skipped silently).
//
// Those schemas type every field but do not forbid unknown ones (the API server does, with
// strict field validation), so a misspelt field (`imagee`) would pass. The validator reads
// every property its schema declares, present or not, and every key of a map: each object is
// validated through a Proxy that records those reads, and a key that was never read is a
// field the schema does not have.
import { readFile } from "node:fs/promises";

const objects = JSON.parse(await readFile(process.argv[2], "utf8"));

async function modelFor(apiVersion, kind) {
  const [group, version] = apiVersion.includes("/") ? apiVersion.split("/") : ["", apiVersion];
  const path = group === "monitoring.coreos.com"
    ? `@kubernetes-models/prometheus-operator/${group}/${version}/${kind}`
    : `kubernetes-models/${group ? `${group}/` : ""}${version}/${kind}`;
  try {
    return (await import(path))[kind];
  } catch {
    return undefined;
  }
}

// A copy of value whose objects record which keys were read; `records` gets each object's keys
// and the set read.
function tracked(value, path, records) {
  if (value === null || typeof value !== "object") return value;
  const read = new Set();
  const copy = Array.isArray(value)
    ? value.map((v, i) => tracked(v, `${path}[${i}]`, records))
    : Object.fromEntries(Object.entries(value).map(([k, v]) => [k, tracked(v, `${path}.${k}`, records)]));
  if (!Array.isArray(value)) records.push({ path, keys: Object.keys(value), read });
  const note = (k) => typeof k === "string" && read.add(k);
  return new Proxy(copy, {
    get: (t, k, r) => (note(k), Reflect.get(t, k, r)),
    has: (t, k) => (note(k), Reflect.has(t, k)),
    getOwnPropertyDescriptor: (t, k) => (note(k), Reflect.getOwnPropertyDescriptor(t, k)),
  });
}

let invalid = 0;
for (const { source, object } of objects) {
  const name = `${source}: ${object?.kind}/${object?.metadata?.name}`;
  const Model = object?.apiVersion && object?.kind ? await modelFor(object.apiVersion, object.kind) : undefined;
  if (!Model) {
    console.log(`${name}: no schema for ${object?.apiVersion} ${object?.kind}`);
    invalid++;
    continue;
  }
  const records = [];
  const errors = [];
  try {
    Model.prototype.validate.call(tracked(object, "", records));
  } catch (e) {
    for (const err of e.errors ?? [{ instancePath: "", message: e.message }])
      errors.push(`${err.instancePath || "/"} ${err.message}${err.params?.allowedValues ? ` ${JSON.stringify(err.params.allowedValues)}` : ""}`);
  }
  // Unknown fields only once the rest is valid: a failed validation stops reading early.
  if (errors.length === 0)
    for (const { path, keys, read } of records)
      for (const k of keys) if (!read.has(k)) errors.push(`${path || "."}.${k}`.replace(/^\.\./, ".") + ": no such field");
  if (errors.length) {
    invalid++;
    console.log(`${name}: INVALID\n  ${errors.join("\n  ")}`);
  } else {
    console.log(`${name}: valid ${object.apiVersion} ${object.kind}`);
  }
}
console.log(`${objects.length - invalid} of ${objects.length} objects valid`);
process.exit(invalid ? 1 : 0);
