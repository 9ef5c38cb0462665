# Simulator replicas: stateless (every request carries its state), so they scale freely. The
# headless Service gives the planner one DNS name that resolves to every ready replica; the HPA
# adds replicas when CPU is busy (Expand is CPU bound) and owns the replica count: the Deployment
# sets none, so `kubectl apply` does not reset what the HPA chose.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-sim}
  template:
    metadata:
      labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9092"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      # Replicas on different nodes (and zones) where the cluster has room for it.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-sim}
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-sim}
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: sim
          image: symbolizer:latest
          imagePullPolicy: IfNotPresent
          command: ["symbolizer-sim"]
          # --workers matches the CPU limit below (a container sees the host's cores).
          args: ["--listen", "0.0.0.0:50052", "--cache_capacity", "64", "--workers", "2",
                 "--metrics_listen", "0.0.0.0:9092",
                 "--shutdown_grace_seconds", "20"]
          ports:
            - {name: grpc, containerPort: 50052, protocol: TCP}
            - {name: metrics, containerPort: 9092, protocol: TCP}
          readinessProbe:
            grpc: {port: 50052, service: symbolizer.v1.SimulatorService}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50052}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 500m, memory: 256Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  clusterIP: None  # headless: DNS returns every ready replica, the planner spreads over them
  publishNotReadyAddresses: false
  selector: {app.kubernetes.io/name: symbolizer-sim}
  ports:
    - {name: grpc, port: 50052, targetPort: grpc, protocol: TCP, appProtocol: grpc}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: symbolizer-sim
  namespace: symbolizer
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: symbolizer-sim}
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
---
# Voluntary disruptions (node drains, upgrades) take down one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-sim}
---
# Only the planner calls this service; Prometheus may scrape its metrics port. (Probes come from
# the kubelet on the pod's node, which NetworkPolicies always admit.)
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: symbolizer-sim
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-sim, app.kubernetes.io/part-of: symbolizer}
spec:
  podSelector:
    matchLabels: {app.kubernetes.io/name: symbolizer-sim}
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-planner}
      ports:
        - {port: grpc, protocol: TCP}
    - from:
        - namespaceSelector: {}
      ports:
        - {port: metrics, protocol: TCP}
