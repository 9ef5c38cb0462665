#!/usr/bin/env node
// Example Node.js client of the Symbolizer planner service.
//
// Loads the .proto files from proto/ at run time (@grpc/proto-loader), optionally checks the
// planner's gRPC health, calls PlannerService.Plan (or PlanStream with --stream) and prints the
// result as JSON, like `symbolizer plan --format json` and client/python/plan_client.py:
//
//   node client/node/plan_client.js --planner 127.0.0.1:50051 --health \
//       --domain ../shared/data/pddlgym/blocks.pddl \
//       --problem ../shared/data/pddlgym/blocks/problem1.pddl
//
// Exit code: 0 solved, 1 no plan, 2 bad input or error (message on stderr).
'use strict';

const fs = require('fs');
const path = require('path');

const USAGE = `usage: plan_client.js --domain FILE --problem FILE [--planner HOST:PORT]
       [--proto-dir DIR] [--world NAME] [--engine NAME] [--goal TEXT]
       [--max-expansions N] [--timeout SECONDS] [--stream] [--health]`;

const BOOLEAN_FLAGS = new Set(['stream', 'health', 'help']);

// Parses `--name value`, `--name=value` and boolean `--flag`; null (after printing why) on error.
function parseArgs(argv) {
  const args = {
    planner: '127.0.0.1:50051',
    'proto-dir': path.join(__dirname, '..', '..', 'proto'),
    domain: '', problem: '', world: 'pddl', engine: '', goal: '',
    'max-expansions': '0', timeout: '120', stream: false, health: false, help: false,
  };
  for (let i = 0; i < argv.length; ++i) {
    const arg = argv[i];
    if (!arg.startsWith('--')) {
      console.error(`plan_client: unexpected argument '${arg}'`);
      return null;
    }
    let name = arg.slice(2);
    let value = null;
    const eq = name.indexOf('=');
    if (eq >= 0) {
      value = name.slice(eq + 1);
      name = name.slice(0, eq);
    }
    if (!(name in args)) {
      console.error(`plan_client: unknown flag --${name}`);
      return null;
    }
    if (BOOLEAN_FLAGS.has(name)) {
      args[name] = value === null ? true : value === 'true';
      continue;
    }
    if (value === null) {
      if (i + 1 >= argv.length) {
        console.error(`plan_client: --${name} needs a value`);
        return null;
      }
      value = argv[++i];
    }
    args[name] = value;
  }
  return args;
}

function loadPackage(protoDir, files) {
  const protoLoader = require('@grpc/proto-loader');
  const grpc = require('@grpc/grpc-js');
  const definition = protoLoader.loadSync(files, {
    includeDirs: [protoDir],
    keepCase: true,    // field names as in the .proto (best_goal_count, not bestGoalCount)
    longs: Number,     // int64 counters fit in a double here
    enums: String,     // outcomes by name
    defaults: true,    // absent scalars read as 0 / '' / false
    oneofs: true,      // `event` names the set member of PlanStreamResponse
  });
  return grpc.loadPackageDefinition(definition);
}

function grpcCodeName(grpc, code) {
  for (const [name, value] of Object.entries(grpc.status)) {
    if (value === code) return name;
  }
  return `CODE_${code}`;
}

function deadlineAfter(seconds) {
  return new Date(Date.now() + seconds * 1000);
}

function checkHealth(grpc, pkg, address, timeout) {
  const health = new pkg.grpc.health.v1.Health(address, grpc.credentials.createInsecure());
  return new Promise((resolve, reject) => {
    health.Check({service: 'symbolizer.v1.PlannerService'}, {deadline: deadlineAfter(timeout)},
        (err, reply) => {
          health.close();
          if (err) return reject(err);
          if (reply.status !== 'SERVING') {
            return reject(new Error(`planner is ${reply.status}, not SERVING`));
          }
          resolve();
        });
  });
}

function planUnary(stub, request, timeout) {
  return new Promise((resolve, reject) => {
    stub.Plan(request, {deadline: deadlineAfter(timeout)}, (err, response) => {
      if (err) return reject(err);
      resolve(response);
    });
  });
}

function planStream(stub, request, timeout) {
  return new Promise((resolve, reject) => {
    let result = null;
    const call = stub.PlanStream(request, {deadline: deadlineAfter(timeout)});
    call.on('data', (event) => {
      if (event.event === 'progress') {
        const p = event.progress;
        console.error(`progress: expanded ${p.expanded} generated ${p.generated} ` +
                      `best goal count ${p.best_goal_count} ` +
                      `elapsed ${Number(p.elapsed_seconds).toFixed(2)}s`);
      } else if (event.event === 'result') {
        result = event.result;
      }
    });
    call.on('error', reject);
    call.on('end', () => {
      if (result === null) return reject(new Error('stream ended without a result'));
      resolve(result);
    });
  });
}

// The JSON printed for a PlanResponse, with the same keys as the Python client's.
function summarize(response) {
  let outcome = String(response.outcome);
  if (outcome.startsWith('OUTCOME_')) outcome = outcome.slice('OUTCOME_'.length);
  const actions = (response.plan && response.plan.actions) || [];
  const stats = response.stats || {};
  return {
    outcome,
    plan: actions.map((a) => `(${[a.name, ...(a.args || [])].join(' ')})`),
    validated: Boolean(response.validated),
    stats: {
      expanded: Number(stats.expanded || 0),
      generated: Number(stats.generated || 0),
      successor_calls: Number(stats.successor_calls || 0),
      search_seconds: Number(stats.search_seconds || 0),
    },
  };
}

async function main(argv) {
  const args = parseArgs(argv);
  if (args === null) {
    console.error(USAGE);
    return 2;
  }
  if (args.help) {
    console.log(USAGE);
    return 0;
  }
  if (!args.domain || !args.problem) {
    console.error('plan_client: --domain and --problem are required');
    console.error(USAGE);
    return 2;
  }
  const maxExpansions = Number(args['max-expansions']);
  const timeout = Number(args.timeout);
  if (!Number.isInteger(maxExpansions) || maxExpansions < 0 || !(timeout > 0)) {
    console.error('plan_client: --max-expansions must be an integer >= 0, --timeout > 0');
    return 2;
  }
  let domain;
  let problem;
  try {
    domain = fs.readFileSync(args.domain, 'utf8');
    problem = fs.readFileSync(args.problem, 'utf8');
  } catch (e) {
    console.error(`plan_client: ${e.message}`);
    return 2;
  }

  let grpc;
  let pkg;
  try {
    grpc = require('@grpc/grpc-js');
    pkg = loadPackage(args['proto-dir'],
                      ['symbolizer/v1/planner.proto', 'grpc_health/v1/health.proto']);
  } catch (e) {
    console.error(`plan_client: cannot load the protos or the npm packages (${e.message}); ` +
                  'run `npm ci` in client/node and check --proto-dir');
    return 2;
  }

  const request = {
    world: args.world, domain_pddl: domain, problem_pddl: problem, engine: args.engine,
    budget: {max_expansions: maxExpansions},
  };
  if (args.goal) request.goal_text = args.goal;

  const stub = new pkg.symbolizer.v1.PlannerService(args.planner,
                                                    grpc.credentials.createInsecure());
  let response;
  try {
    if (args.health) await checkHealth(grpc, pkg, args.planner, timeout);
    response = args.stream ? await planStream(stub, request, timeout)
                           : await planUnary(stub, request, timeout);
  } catch (e) {
    if (typeof e.code === 'number') {
      console.error(`plan_client: ${grpcCodeName(grpc, e.code)}: ${e.details}`);
    } else {
      console.error(`plan_client: ${e.message}`);
    }
    return 2;
  } finally {
    stub.close();
  }
  const summary = summarize(response);
  console.log(JSON.stringify(summary, null, 2));
  return summary.outcome === 'SOLVED' ? 0 : 1;
}

if (require.main === module) {
  main(process.argv.slice(2)).then((code) => { process.exitCode = code; });
}

module.exports = {parseArgs, summarize, loadPackage, grpcCodeName, deadlineAfter};
